#pragma once
#include <filesystem>
#include <memory>
#include <vector>

#include "ttool/render/color.hpp"

namespace ttool::render {

// A linear RGB float image, row-major, row 0 at the top.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<float> rgb;  // 3 floats per pixel

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, 0.0f) {}

  Rgb pixel(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
  void set_pixel(int x, int y, const Rgb& c) {
    const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
    rgb[i] = c[0];
    rgb[i + 1] = c[1];
    rgb[i + 2] = c[2];
  }

  // Bilinear lookup at texture coordinates (u, v) in [0, 1) (v = 0 at the top row, pixel
  // centres at (i + 0.5) / size). Tiled: both coordinates repeat.
  Rgb bilinear_tiled(float u, float v) const;
  // For equirectangular maps: u repeats (longitude), v is clamped (the poles).
  Rgb bilinear_equirect(float u, float v) const;
};

// Reads an image with OpenImageIO (ImageInput) as linear RGB: 8- and 16-bit files (PNG, JPEG, TIFF) are
// decoded from sRGB, float files (Radiance HDR, OpenEXR) are taken as linear; grey images are
// replicated to RGB and alpha is dropped. Images are cached per path for the life of the
// process, so scenes rebuilt per frame share one copy. Throws ttool::Error naming the file.
std::shared_ptr<const Image> load_image(const std::filesystem::path& path);

}  // namespace ttool::render
