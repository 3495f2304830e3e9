// The tip circle is fitted to the carved points themselves (before the wrap), in the plate's
// mid-plane, so the corners are gone before the wrap closes the surface over them. The points of
// the roof zone (from the cut to the roof trim's top) take no part in the fit: the corners are there.
// Only there are points dropped: above it the outline is what the silhouettes carved, and where
// their masks bit the rim the fit comes out small (on one capture 88.6 mm for a 95 mm blade) and
// would cut teeth that the photos show.
#include <algorithm>
#include <cmath>
#include <vector>

#include "../disc/tooth_circle.hpp"
#include "ttool/mesh/plate.hpp"

namespace ttool::mesh {

std::optional<DiscClip> clip_to_tooth_circle(IsolatedTool& tool, double min_margin_mm) {
  if (tool.points.size() < 3) return std::nullopt;
  const PlateFit plane = fit_plate_midplane(tool.region);
  // The outline below the roof's top is the trim's extrusion, not the blade's: fit above it.
  const double above = std::max(tool.roof_trim_top_height_mm, tool.stand_top_height_mm);
  std::vector<Eigen::Vector3d> outline;
  for (const auto& p : tool.points)
    if (p.dot(tool.up) > above) outline.push_back(p);
  const auto circle = fit_tooth_circle(outline, plane.centre_mm, plane.normal);
  if (!circle) return std::nullopt;
  DiscClip clip;
  clip.centre_mm = circle->centre;
  clip.normal = plane.normal;
  clip.tip_radius_mm = circle->radius;
  clip.tips = circle->tips;
  // Carved teeth are blunted unevenly (every view's mask rounds their tips a little), so the
  // limit is the outermost tip the fit kept, not the median one, and never inside the farthest
  // point above the roof zone: no tooth the silhouettes carved is cut.
  const auto off_axis = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d d = p - clip.centre_mm;
    return (d - d.dot(clip.normal) * clip.normal).norm();
  };
  double farthest = circle->outermost_tip;
  for (const auto& p : outline) farthest = std::max(farthest, off_axis(p));
  clip.limit_mm = farthest + min_margin_mm;
  const bool with_normals = tool.normals.size() == tool.points.size();
  std::size_t kept = 0;
  for (std::size_t i = 0; i < tool.points.size(); ++i) {
    if (tool.points[i].dot(tool.up) <= above && off_axis(tool.points[i]) > clip.limit_mm) {
      ++clip.points_dropped;
      continue;
    }
    tool.points[kept] = tool.points[i];
    if (with_normals) tool.normals[kept] = tool.normals[i];
    ++kept;
  }
  tool.points.resize(kept);
  if (with_normals) tool.normals.resize(kept);
  return clip;
}

}  // namespace ttool::mesh
