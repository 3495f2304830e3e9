#pragma once
// Isolation of the tool head in a carved hull: the stand it stands in is cut off where the
// horizontal cross-section of the hull narrows from the stand's to the tool's (or flat at the
// stand height the user measured), and only the largest connected part above the cut is kept
// (clutter and shadows go). Method: docs/carving.md.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "ttool/mesh/visual_hull.hpp"

namespace ttool::mesh {

struct IsolationOptions {
  Eigen::Vector3d up = {0, 0, -1};  // board normal pointing away from the table; heights are p·up (board plane through 0)
  // A stand is there when the hull's cross-section at its base is at least this many times the
  // median cross-section of its upper half.
  double stand_area_ratio = 1.5;
  // Above the stand's top face the hull still holds a "roof" the cameras cannot carve (they look
  // down on the face); the cut goes where the section has shrunk to within this factor of the
  // narrowest section in the next `neck_search_mm`.
  double neck_tolerance = 1.1;
  double neck_search_mm = 40.0;
  // The stand's height above the board in mm, measured by the user (a calliper on the block).
  // When > 0 it replaces the automatic search, which fails when the tool is wider than its stand:
  // the hull is cut flat at this height, the uncarvable roof on the stand's face is trimmed to
  // the tool's section at the neck above it, and the cut face is closed with cap points.
  // 0 = automatic.
  double stand_height_mm = 0.0;
  // Holes in the surface points wider than about 2 alpha let the wrap into the solid (a double
  // skin instead of a solid); the region's boundary faces with no point within this distance
  // (mm) are added as points. 0 = off.
  double gap_mm = 1.0;
};

struct IsolatedTool {
  std::vector<Eigen::Vector3d> points, normals;  // the tool head's surface points only
  double stand_top_height_mm = 0.0;   // height above the board of the cut (0 when no stand was found)
  double stand_face_height_mm = 0.0;  // where the stand's full cross-section ends (its top face, ± a cell)
  bool stand_found = false;
  bool stand_height_given = false;    // the cut is IsolationOptions::stand_height_mm, not searched
  // With a given stand height: the top of the zone above the cut where the roof was trimmed to
  // the tool's section at that height (= stand_top_height_mm when nothing was trimmed), and the
  // points made for the trimmed zone's sides and the cut face.
  double roof_trim_top_height_mm = 0.0;
  std::size_t side_points_added = 0, cap_points_added = 0;
  std::size_t gap_points_added = 0;   // occupancy boundary faces put into holes of the points
  Eigen::Vector3d up = {0, 0, -1};     // the unit direction heights were measured along
  std::size_t components_dropped = 0;  // connected parts other than the kept one (before and after the cut)
  OccupancyGrid region;                // the kept part's cells
  // The cross-section profile used for the cut, for reports: area in mm² per height step from
  // profile_base_height_mm upwards.
  std::vector<double> section_area_mm2;
  double profile_base_height_mm = 0.0;
  double profile_step_mm = 0.0;
};

// Throws ttool::Error when the hull is empty (nothing to isolate), `up` is not a direction, or
// the given stand height is negative, not finite, or leaves nothing of the hull above it.
IsolatedTool isolate_tool_head(const CarvedHull& hull, const IsolationOptions& options);

}  // namespace ttool::mesh
