#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "ttool/mesh/visual_hull.hpp"

namespace ttool::mesh::isolate_detail {

// 26-connected parts of the occupied cells: label per cell (0 = empty, parts 1…n, numbered in
// cell order) and the cell count of each part (index 0 unused).
struct Components {
  std::vector<std::uint32_t> label;
  std::vector<std::size_t> size;
};
Components connected_components(const OccupancyGrid& grid);
// The label of the largest part (the first in cell order on ties), 0 when the grid is empty.
std::uint32_t largest_component(const Components& parts);
// Of the parts that reach below the height `standing_below` along `up` (all parts when none does),
// the one that reaches highest (the larger on ties); 0 when the grid is empty.
std::uint32_t highest_standing_component(const OccupancyGrid& grid, const Components& parts, const Eigen::Vector3d& up,
                                        double standing_below);
OccupancyGrid keep_component(const OccupancyGrid& grid, const Components& parts, std::uint32_t label);

struct SectionProfile {
  double base_height = 0.0;  // height of the lower edge of bin 0
  double step = 0.0;
  std::vector<double> area_mm2;
};
// Area of the occupied cells per height bin (one cell thick), heights measured along `up`.
SectionProfile section_profile(const OccupancyGrid& grid, const Eigen::Vector3d& up);

struct StandCut {
  bool found = false;
  double face_height = 0.0;
  double cut_height = 0.0;
  // Given stand heights only: cells in [cut_height, roof_top) are trimmed to the section at roof_top.
  double roof_top = 0.0;
};
StandCut find_stand_cut(const SectionProfile& profile, double area_ratio, double neck_tolerance, double neck_search_mm);
// The cut at a stand height the user measured; roof_top is the neck above it, found as in
// find_stand_cut but searched from the cut.
StandCut given_stand_cut(const SectionProfile& profile, double stand_height, double neck_tolerance, double neck_search_mm);

// With a given stand height: the hull between the cut and roof_top is trimmed to the section
// just above roof_top, the hull points there are replaced by that section's side points copied
// down, and the cut face gets cap points. Adds to `points`/`normals`; returns the counts.
struct RoofTrim {
  std::size_t side_points = 0, cap_points = 0;
};
void trim_roof(OccupancyGrid& region, const Eigen::Vector3d& up, double cut_height, double roof_top);
RoofTrim close_given_cut(const OccupancyGrid& region, const Eigen::Vector3d& up, double cut_height, double roof_top,
                         double point_spacing, std::vector<Eigen::Vector3d>& points,
                         std::vector<Eigen::Vector3d>& normals);

// Adds the centres of the region's boundary faces that have no point within gap_mm (normals:
// the face's outward axis), so that the wrap cannot enter the solid through holes in the points.
// Returns how many were added.
std::size_t fill_point_gaps(const OccupancyGrid& region, double gap_mm, std::vector<Eigen::Vector3d>& points,
                            std::vector<Eigen::Vector3d>& normals);

}  // namespace ttool::mesh::isolate_detail
