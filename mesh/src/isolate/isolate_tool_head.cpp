#include <fmt/format.h>

#include <cmath>

#include "isolate_steps.hpp"
#include "ttool/core/error.hpp"
#include "ttool/mesh/isolate.hpp"

namespace ttool::mesh {

using namespace isolate_detail;

namespace {

// Surface points sit on the boundary, so their own cell may be empty: any occupied neighbour counts.
bool touches(const OccupancyGrid& region, const Eigen::Vector3d& p) {
  const Eigen::Vector3i c = region.cell_of(p);
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (region.at(c.x() + dx, c.y() + dy, c.z() + dz)) return true;
      }
  return false;
}

}  // namespace

IsolatedTool isolate_tool_head(const CarvedHull& hull, const IsolationOptions& options) {
  if (!options.up.allFinite() || options.up.norm() < 1e-9) {
    throw Error(fmt::format("IsolationOptions::up = ({}, {}, {}) is not a direction; give the board normal pointing away "
                            "from the table, (0, 0, -1) in the board frame.",
                            options.up.x(), options.up.y(), options.up.z()));
  }
  if (hull.occupancy.occupied.empty() || hull.occupancy.count() == 0) {
    throw Error("isolate_tool_head: the carved hull is empty; check that the masks show the tool and that "
                "HullOptions::bounds_mm contains it.");
  }
  const Eigen::Vector3d up = options.up.normalized();
  IsolatedTool tool;
  tool.up = up;

  if (!std::isfinite(options.stand_height_mm) || options.stand_height_mm < 0.0) {
    throw Error(fmt::format("IsolationOptions::stand_height_mm = {} is not a height; give the stand's measured height "
                            "above the board in mm (--stand-height), or 0 to find the stand automatically.",
                            options.stand_height_mm));
  }
  const bool given = options.stand_height_mm > 0.0;

  // Clutter and shadows first, so that they do not widen the profile. With the stand's height
  // given, the tool stands on a stand, so the part kept is the one that reaches highest: a wide
  // box on the table, with the roof its silhouettes cannot carve away, can outweigh the tool and
  // its stand. Only parts that reach down to the stand count: a tooth tip the carving cut loose
  // floats above the rest.
  const Components all = connected_components(hull.occupancy);
  OccupancyGrid region =
      keep_component(hull.occupancy, all, given ? highest_standing_component(hull.occupancy, all, up, options.stand_height_mm)
                                        : largest_component(all));
  tool.components_dropped = all.size.size() - 2;

  const SectionProfile profile = section_profile(region, up);
  tool.section_area_mm2 = profile.area_mm2;
  tool.profile_base_height_mm = profile.base_height;
  tool.profile_step_mm = profile.step;
  const StandCut cut =
      given ? given_stand_cut(profile, options.stand_height_mm, options.neck_tolerance, options.neck_search_mm)
            : find_stand_cut(profile, options.stand_area_ratio, options.neck_tolerance, options.neck_search_mm);
  if (cut.found) {
    tool.stand_found = true;
    tool.stand_height_given = given;
    tool.stand_face_height_mm = cut.face_height;
    tool.stand_top_height_mm = cut.cut_height;
    tool.roof_trim_top_height_mm = given ? cut.roof_top : cut.cut_height;
    for (int k = 0; k < region.size.z(); ++k)
      for (int j = 0; j < region.size.y(); ++j)
        for (int i = 0; i < region.size.x(); ++i) {
          if (region.centre(i, j, k).dot(up) < cut.cut_height) region.occupied[region.index(i, j, k)] = 0;
        }
    if (given) trim_roof(region, up, cut.cut_height, cut.roof_top);
    const Components above = connected_components(region);
    region = keep_component(region, above, largest_component(above));
    if (above.size.size() > 2) tool.components_dropped += above.size.size() - 2;
  }
  if (region.count() == 0) {
    throw Error(given ? fmt::format("isolate_tool_head: nothing of the hull is left above the given stand height of {} mm; "
                                    "measure the stand again (its top above the board) and give that to --stand-height.",
                                    options.stand_height_mm)
                      : std::string("isolate_tool_head: nothing of the hull is left above the stand; check "
                                    "IsolationOptions::up and that the masks show the tool above its stand."));
  }

  // With a given height the hull's own points in the trimmed roof are the roof's, not the tool's.
  const double lowest_kept = given ? cut.roof_top : cut.cut_height;
  for (std::size_t i = 0; i < hull.points.size(); ++i) {
    const Eigen::Vector3d& p = hull.points[i];
    if (cut.found && p.dot(up) < lowest_kept) continue;
    if (!touches(region, p)) continue;
    tool.points.push_back(p);
    tool.normals.push_back(hull.normals[i]);
  }
  if (given) {
    const RoofTrim closed = close_given_cut(region, up, cut.cut_height, cut.roof_top,
                                            hull.voxel_mm > 0.0 ? hull.voxel_mm : region.cell_mm, tool.points,
                                            tool.normals);
    tool.side_points_added = closed.side_points;
    tool.cap_points_added = closed.cap_points;
  }
  if (options.gap_mm > 0.0) tool.gap_points_added = fill_point_gaps(region, options.gap_mm, tool.points, tool.normals);
  tool.region = std::move(region);
  return tool;
}

}  // namespace ttool::mesh
