#pragma once
// 8-bit images encoded in memory (so one encoding can be written to several places, atomically)
// and decoded again, through OpenImageIO. Same pixels → same bytes.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace ttool::render::dataset {

struct Image8 {
  int width = 0;
  int height = 0;
  int channels = 3;
  std::vector<std::uint8_t> pixels;  // row-major, `channels` per pixel
};

// By the extension of `name` (".png", ".jpg" or ".jpeg"; `name` only picks the format and
// appears in messages). Colour images are tagged sRGB.
std::string encode_image8(const Image8& image, const std::filesystem::path& name, int jpeg_quality);

// Reads an 8-bit image file (any channel count OpenImageIO reads); throws ttool::Error naming it.
Image8 decode_image8(const std::filesystem::path& path);

}  // namespace ttool::render::dataset
