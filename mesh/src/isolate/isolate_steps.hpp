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
};
StandCut find_stand_cut(const SectionProfile& profile, double area_ratio, double neck_tolerance, double neck_search_mm);

}  // namespace ttool::mesh::isolate_detail
