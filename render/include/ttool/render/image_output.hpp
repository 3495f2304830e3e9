#pragma once
// Converting and writing RenderOutput channels; docs/formats/render-output.md describes each
// file. Every write is atomic (ttool::write_file_atomic) and byte-identical for identical input.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "ttool/render/render.hpp"

namespace ttool::render {

enum class ToneCurve {
  clip,      // exposure, then clip to [0, 1]
  reinhard,  // x / (1 + x) per channel
  filmic,    // Narkowicz's fit of the ACES reference rendering transform
};

struct ToneMapping {
  float exposure_stops = 0.0f;  // linear values are multiplied by 2^exposure_stops first
  ToneCurve curve = ToneCurve::filmic;
};

// 8-bit sRGB-encoded RGB, 3 bytes per pixel, after exposure and tone curve.
std::vector<std::uint8_t> to_srgb8(const RenderOutput& output, const ToneMapping& tone = {});

// By extension: .png (8-bit sRGB), .jpg/.jpeg (sRGB, `jpeg_quality`), .exr (linear float RGB,
// no tone mapping).
void write_rgb_image(const std::filesystem::path& path, const RenderOutput& output, const ToneMapping& tone = {},
                     int jpeg_quality = 95);

// The instance mask as a single-channel 16-bit PNG: each pixel holds the instance id.
void write_instance_mask_png(const std::filesystem::path& path, const RenderOutput& output);

// A binary mask (values 0/1, as visible_mask() and full_masks hold) as an 8-bit PNG with 0 and
// 255, the BOP convention for mask/ and mask_visib/ files.
void write_binary_mask_png(const std::filesystem::path& path, const std::vector<std::uint8_t>& mask, int width,
                           int height);

enum class DepthKind {
  z,    // along the optical axis (BOP, most depth sensors)
  ray,  // along the pixel's ray from the camera centre
};

// Depth in millimetres as a single-channel 32-bit float OpenEXR (channel "Y"); 0 = no surface.
void write_depth_exr(const std::filesystem::path& path, const RenderOutput& output, DepthKind kind = DepthKind::z);

// Depth as a 16-bit PNG, value = round(depth_mm / mm_per_unit), BOP style (mm_per_unit is BOP's
// depth_scale). Depths that do not fit in 16 bits are written as 0 (unknown); returns how many.
std::size_t write_depth_png(const std::filesystem::path& path, const RenderOutput& output,
                            DepthKind kind = DepthKind::z, double mm_per_unit = 0.1);

}  // namespace ttool::render
