#pragma once
// Per-instance numbers measured on the written masks and depth: BOP's scene_gt_info entry and the
// COCO annotation. Masks hold 0/1 per pixel, row-major, width × height.
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

namespace ttool::render::dataset {

struct MaskExtent {
  long count = 0;
  int x_min = 0, y_min = 0, x_max = -1, y_max = -1;  // inclusive pixel bounds; meaningless when count == 0
};
MaskExtent measure_mask(const std::vector<std::uint8_t>& mask, int width, int height);

// The 16-bit values of the depth PNG: round(depth_mm / mm_per_unit), 0 for no surface and for
// depths that do not fit (exactly what write_depth_png stores).
std::vector<std::uint16_t> depth_png_units(const std::vector<float>& depth_mm, double mm_per_unit);

// BOP's scene_gt_info entry, computed as bop_toolkit's calc_gt_info does but from exact masks:
// bbox_* = [x, y, x_max - x, y_max - y] or [-1, -1, -1, -1] when nothing is visible.
nlohmann::json bop_gt_info(const std::vector<std::uint8_t>& full_mask, const std::vector<std::uint8_t>& visible_mask,
                           const std::vector<std::uint16_t>& depth_units, int width, int height);

// COCO's uncompressed RLE of a mask: {"size": [height, width], "counts": [...]}, runs in
// column-major order starting with a run of zeros (pycocotools' convention).
nlohmann::json coco_rle(const std::vector<std::uint8_t>& mask, int width, int height);

// The COCO bbox [x, y, width, height] in pixels covered (x_max - x + 1), as pycocotools' toBbox.
std::array<int, 4> coco_bbox(const MaskExtent& extent);

}  // namespace ttool::render::dataset
