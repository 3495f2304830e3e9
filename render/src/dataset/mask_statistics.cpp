#include "mask_statistics.hpp"

#include <algorithm>
#include <cmath>

namespace ttool::render::dataset {

MaskExtent measure_mask(const std::vector<std::uint8_t>& mask, int width, int height) {
  MaskExtent e;
  e.x_min = width;
  e.y_min = height;
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* row = mask.data() + static_cast<std::size_t>(y) * width;
    for (int x = 0; x < width; ++x) {
      if (!row[x]) continue;
      ++e.count;
      e.x_min = std::min(e.x_min, x);
      e.x_max = std::max(e.x_max, x);
      e.y_min = std::min(e.y_min, y);
      e.y_max = std::max(e.y_max, y);
    }
  }
  return e;
}

std::vector<std::uint16_t> depth_png_units(const std::vector<float>& depth_mm, double mm_per_unit) {
  std::vector<std::uint16_t> units(depth_mm.size(), 0);
  for (std::size_t i = 0; i < depth_mm.size(); ++i) {
    if (!(depth_mm[i] > 0.0f)) continue;
    const double value = std::round(static_cast<double>(depth_mm[i]) / mm_per_unit);
    if (value <= 65535.0) units[i] = static_cast<std::uint16_t>(value);
  }
  return units;
}

namespace {

nlohmann::json bop_bbox(const MaskExtent& e, bool defined) {
  if (!defined) return {-1, -1, -1, -1};
  return {e.x_min, e.y_min, e.x_max - e.x_min, e.y_max - e.y_min};
}

}  // namespace

nlohmann::json bop_gt_info(const std::vector<std::uint8_t>& full_mask, const std::vector<std::uint8_t>& visible_mask,
                           const std::vector<std::uint16_t>& depth_units, int width, int height) {
  const MaskExtent all = measure_mask(full_mask, width, height);
  const MaskExtent visible = measure_mask(visible_mask, width, height);
  long valid = 0;
  for (std::size_t i = 0; i < full_mask.size(); ++i) valid += (full_mask[i] && depth_units[i] > 0) ? 1 : 0;
  const double visib_fract = all.count > 0 ? static_cast<double>(visible.count) / static_cast<double>(all.count) : 0.0;
  // bop_toolkit leaves both boxes undefined when nothing is visible, so loaders skip the instance.
  const bool seen = visible.count > 0;
  return {{"bbox_obj", bop_bbox(all, seen)},     {"bbox_visib", bop_bbox(visible, seen)},
          {"px_count_all", all.count},          {"px_count_valid", valid},
          {"px_count_visib", visible.count},    {"visib_fract", visib_fract}};
}

nlohmann::json coco_rle(const std::vector<std::uint8_t>& mask, int width, int height) {
  std::vector<long> counts;
  std::uint8_t current = 0;
  long run = 0;
  for (int x = 0; x < width; ++x) {
    for (int y = 0; y < height; ++y) {
      const std::uint8_t value = mask[static_cast<std::size_t>(y) * width + x] ? 1 : 0;
      if (value != current) {
        counts.push_back(run);
        run = 0;
        current = value;
      }
      ++run;
    }
  }
  counts.push_back(run);
  return {{"size", {height, width}}, {"counts", counts}};
}

std::array<int, 4> coco_bbox(const MaskExtent& e) {
  if (e.count == 0) return {0, 0, 0, 0};
  return {e.x_min, e.y_min, e.x_max - e.x_min + 1, e.y_max - e.y_min + 1};
}

}  // namespace ttool::render::dataset
