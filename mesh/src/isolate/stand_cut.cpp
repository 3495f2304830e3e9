// The stand is the wide block at the bottom of the hull. Cameras look down on its top face, so the
// hull keeps a roof over the face that narrows with height until it meets the tool: the cut goes
// at that neck, not at the face, or the roof would stay on the tool as a flared skirt.
#include <algorithm>
#include <cmath>

#include "isolate_steps.hpp"

namespace ttool::mesh::isolate_detail {

namespace {

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

}  // namespace

SectionProfile section_profile(const OccupancyGrid& grid, const Eigen::Vector3d& up) {
  SectionProfile profile;
  profile.step = grid.cell_mm;
  double low = 1e300;
  double high = -1e300;
  for (int k = 0; k < grid.size.z(); ++k)
    for (int j = 0; j < grid.size.y(); ++j)
      for (int i = 0; i < grid.size.x(); ++i) {
        if (!grid.occupied[grid.index(i, j, k)]) continue;
        const double h = grid.centre(i, j, k).dot(up);
        low = std::min(low, h);
        high = std::max(high, h);
      }
  if (low > high) return profile;
  profile.base_height = low - 0.5 * profile.step;
  profile.area_mm2.assign(static_cast<std::size_t>(std::floor((high - profile.base_height) / profile.step)) + 1, 0.0);
  // Volume per bin over the bin's thickness: exact for an axis-aligned `up`, a fair average otherwise.
  const double cell_area = grid.cell_mm * grid.cell_mm * grid.cell_mm / profile.step;
  for (int k = 0; k < grid.size.z(); ++k)
    for (int j = 0; j < grid.size.y(); ++j)
      for (int i = 0; i < grid.size.x(); ++i) {
        if (!grid.occupied[grid.index(i, j, k)]) continue;
        const auto bin = static_cast<std::size_t>(std::floor((grid.centre(i, j, k).dot(up) - profile.base_height) / profile.step));
        profile.area_mm2[std::min(bin, profile.area_mm2.size() - 1)] += cell_area;
      }
  return profile;
}

StandCut find_stand_cut(const SectionProfile& profile, double area_ratio, double neck_tolerance, double neck_search_mm) {
  StandCut cut;
  const std::vector<double>& area = profile.area_mm2;
  const std::size_t bins = area.size();
  if (bins < 6) return cut;
  const double base = median({area[0], area[1], area[2]});
  const double upper = median(std::vector<double>(area.begin() + static_cast<std::ptrdiff_t>(bins / 2), area.end()));
  if (!(base >= area_ratio * upper)) return cut;
  std::size_t face = 0;
  while (face < bins && area[face] >= 0.9 * base) ++face;
  if (face >= bins) return cut;
  const std::size_t search_end = std::min(bins, face + 1 + static_cast<std::size_t>(std::ceil(neck_search_mm / profile.step)));
  double narrowest = area[face];
  for (std::size_t b = face; b < search_end; ++b) narrowest = std::min(narrowest, area[b]);
  std::size_t neck = face;
  while (neck < search_end && area[neck] > neck_tolerance * narrowest) ++neck;
  cut.found = true;
  cut.face_height = profile.base_height + static_cast<double>(face) * profile.step;
  // The bin at the neck is the first kept: cut at its lower edge.
  cut.cut_height = profile.base_height + static_cast<double>(neck) * profile.step;
  cut.roof_top = cut.cut_height;
  return cut;
}

// The user measured the stand, so the cut is flat at that height whatever the tool's width. The
// roof still stands on the face above it: its top is the neck, searched as above but from the cut.
StandCut given_stand_cut(const SectionProfile& profile, double stand_height, double neck_tolerance, double neck_search_mm) {
  StandCut cut;
  cut.found = true;
  cut.face_height = stand_height;
  cut.cut_height = stand_height;
  cut.roof_top = stand_height;
  const std::vector<double>& area = profile.area_mm2;
  if (area.empty() || !(profile.step > 0.0)) return cut;
  // The first bin whose cells (centres) the cut keeps.
  const double first_value = std::ceil((stand_height - profile.base_height) / profile.step - 0.5);
  if (first_value >= static_cast<double>(area.size())) return cut;
  const auto first = static_cast<std::size_t>(std::max(0.0, first_value));
  const std::size_t search_end =
      std::min(area.size(), first + 1 + static_cast<std::size_t>(std::ceil(neck_search_mm / profile.step)));
  double narrowest = area[first];
  for (std::size_t b = first; b < search_end; ++b) narrowest = std::min(narrowest, area[b]);
  std::size_t neck = first;
  while (neck < search_end && area[neck] > neck_tolerance * narrowest) ++neck;
  // Two cells of margin: at the neck the section is still up to neck_tolerance of the tool's.
  if (neck < search_end) neck = std::min(search_end, neck + 2);
  cut.roof_top = std::max(stand_height, profile.base_height + static_cast<double>(neck) * profile.step);
  return cut;
}

}  // namespace ttool::mesh::isolate_detail
