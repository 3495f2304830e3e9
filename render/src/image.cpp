#include "ttool/render/image.hpp"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

#include "ttool/core/error.hpp"

namespace ttool::render {
namespace {

struct Tap {
  int i0, i1;
  float w1;
};

Tap tap_repeat(float t, int size) {
  t -= std::floor(t);  // [0, 1): keeps the index small for heavily tiled textures
  const float x = t * static_cast<float>(size) - 0.5f;
  const float fl = std::floor(x);
  int i0 = static_cast<int>(fl);
  if (i0 < 0) i0 += size;
  if (i0 >= size) i0 -= size;
  const int i1 = i0 + 1 == size ? 0 : i0 + 1;
  return {i0, i1, x - fl};
}

Tap tap_clamp(float t, int size) {
  const float x = std::clamp(t * static_cast<float>(size) - 0.5f, 0.0f, static_cast<float>(size - 1));
  const int i0 = std::min(static_cast<int>(x), size - 1);
  return {i0, std::min(i0 + 1, size - 1), x - static_cast<float>(i0)};
}

Rgb blend(const Image& image, const Tap& tx, const Tap& ty) {
  const Rgb top = (1.0f - tx.w1) * image.pixel(tx.i0, ty.i0) + tx.w1 * image.pixel(tx.i1, ty.i0);
  const Rgb bottom = (1.0f - tx.w1) * image.pixel(tx.i0, ty.i1) + tx.w1 * image.pixel(tx.i1, ty.i1);
  return (1.0f - ty.w1) * top + ty.w1 * bottom;
}

bool is_float_format(OIIO::TypeDesc format) {
  return format.basetype == OIIO::TypeDesc::FLOAT || format.basetype == OIIO::TypeDesc::HALF ||
         format.basetype == OIIO::TypeDesc::DOUBLE;
}

// sRGB decoding table for integer pixels of `levels` values.
std::vector<float> srgb_table(int levels) {
  std::vector<float> table(levels);
  for (int i = 0; i < levels; ++i) table[i] = srgb_decode(static_cast<float>(i) / static_cast<float>(levels - 1));
  return table;
}

template <typename T>
std::vector<T> read_pixels(OIIO::ImageInput& in, OIIO::TypeDesc type, const std::filesystem::path& path) {
  const OIIO::ImageSpec& spec = in.spec();
  std::vector<T> raw(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
  if (!in.read_image(0, 0, 0, spec.nchannels, type, raw.data())) {
    throw Error("cannot decode the pixels of " + path.string() + " (" + in.geterror() + "); re-save it as PNG or EXR.");
  }
  return raw;
}

std::shared_ptr<const Image> read_image(const std::filesystem::path& path) {
  if (!std::filesystem::is_regular_file(path)) {
    throw Error("image file " + path.string() + " does not exist; give the path of a PNG, JPEG, HDR or EXR file.");
  }
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) {
    throw Error("cannot read image " + path.string() + " (" + OIIO::geterror() +
                "); convert it to PNG, JPEG, HDR or EXR.");
  }
  const OIIO::ImageSpec spec = in->spec();
  const int channels = spec.nchannels;
  if (channels < 1 || spec.width < 1 || spec.height < 1) {
    throw Error("image " + path.string() + " has no pixels; replace it with a non-empty image.");
  }
  auto image = std::make_shared<Image>(spec.width, spec.height);
  const std::size_t count = static_cast<std::size_t>(spec.width) * spec.height;
  auto convert = [&](const auto& raw, auto&& to_linear) {
    for (std::size_t i = 0; i < count; ++i) {
      for (int c = 0; c < 3; ++c) image->rgb[i * 3 + c] = to_linear(raw[i * channels + (channels >= 3 ? c : 0)]);
    }
  };
  if (is_float_format(spec.format)) {
    convert(read_pixels<float>(*in, OIIO::TypeDesc::FLOAT, path),
            [](float v) { return std::isfinite(v) ? std::max(0.0f, v) : 0.0f; });
  } else if (spec.format.basetype == OIIO::TypeDesc::UINT8) {
    const auto table = srgb_table(256);
    convert(read_pixels<std::uint8_t>(*in, OIIO::TypeDesc::UINT8, path), [&](std::uint8_t v) { return table[v]; });
  } else {
    const auto table = srgb_table(65536);
    convert(read_pixels<std::uint16_t>(*in, OIIO::TypeDesc::UINT16, path), [&](std::uint16_t v) { return table[v]; });
  }
  return image;
}

}  // namespace

Rgb Image::bilinear_tiled(float u, float v) const { return blend(*this, tap_repeat(u, width), tap_repeat(v, height)); }

Rgb Image::bilinear_equirect(float u, float v) const {
  return blend(*this, tap_repeat(u, width), tap_clamp(v, height));
}

std::shared_ptr<const Image> load_image(const std::filesystem::path& path) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const Image>> cache;
  const std::string key = std::filesystem::absolute(path).lexically_normal().string();
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (auto it = cache.find(key); it != cache.end()) return it->second;
  }
  auto image = read_image(path);
  std::lock_guard<std::mutex> lock(mutex);
  return cache.emplace(key, std::move(image)).first->second;
}

}  // namespace ttool::render
