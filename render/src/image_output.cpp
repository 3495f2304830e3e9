#include "ttool/render/image_output.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>
#include <string_view>

#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"

namespace ttool::render {
namespace {

float tone_map(float x, const ToneMapping& tone) {
  x = std::max(0.0f, x) * std::exp2(tone.exposure_stops);
  switch (tone.curve) {
    case ToneCurve::clip:
      return std::min(x, 1.0f);
    case ToneCurve::reinhard:
      return x / (1.0f + x);
    case ToneCurve::filmic:
      return std::clamp((x * (2.51f * x + 0.03f)) / (x * (2.43f * x + 0.59f) + 0.14f), 0.0f, 1.0f);
  }
  return std::min(x, 1.0f);
}

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

void check_size(const RenderOutput& output, std::size_t values_per_pixel, std::size_t actual, const char* channel) {
  if (output.width < 1 || output.height < 1 ||
      actual != static_cast<std::size_t>(output.width) * output.height * values_per_pixel) {
    throw Error(std::string("the render output's ") + channel + " channel does not match its " +
                std::to_string(output.width) + "×" + std::to_string(output.height) + " size; write a complete render.");
  }
}

// Encodes in memory through OpenImageIO's IOProxy, then writes the bytes atomically.
void encode_and_write(const std::filesystem::path& path, const OIIO::ImageSpec& spec, OIIO::TypeDesc pixel_type,
                      const void* pixels, std::string_view format) {
  auto out = OIIO::ImageOutput::create(std::string(format));
  if (!out) {
    throw Error("OpenImageIO cannot write " + std::string(format) + " (" + OIIO::geterror() + "), needed for " +
                path.string() + "; install OpenImageIO with that format.");
  }
  OIIO::Filesystem::IOVecOutput memory;
  out->set_ioproxy(&memory);
  if (!out->open(path.filename().string(), spec) || !out->write_image(pixel_type, pixels) || !out->close()) {
    throw Error("cannot encode " + path.string() + " (" + out->geterror() + "); check the file name's extension.");
  }
  const auto& bytes = memory.buffer();
  write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

const std::vector<float>& depth_of(const RenderOutput& output, DepthKind kind) {
  return kind == DepthKind::z ? output.depth_z : output.depth_ray;
}

}  // namespace

std::vector<std::uint8_t> to_srgb8(const RenderOutput& output, const ToneMapping& tone) {
  check_size(output, 3, output.rgb.size(), "rgb");
  std::vector<std::uint8_t> bytes(output.rgb.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    const float encoded = srgb_encode(tone_map(output.rgb[i], tone));
    bytes[i] = static_cast<std::uint8_t>(std::lround(255.0f * encoded));
  }
  return bytes;
}

void write_rgb_image(const std::filesystem::path& path, const RenderOutput& output, const ToneMapping& tone,
                     int jpeg_quality) {
  const std::string ext = lower_extension(path);
  if (ext == ".exr") {
    check_size(output, 3, output.rgb.size(), "rgb");
    OIIO::ImageSpec spec(output.width, output.height, 3, OIIO::TypeDesc::FLOAT);
    spec.attribute("compression", "zip");
    encode_and_write(path, spec, OIIO::TypeDesc::FLOAT, output.rgb.data(), "openexr");
    return;
  }
  if (ext != ".png" && ext != ".jpg" && ext != ".jpeg") {
    throw Error("cannot write a colour image as '" + ext + "' (" + path.string() + "); use .png, .jpg or .exr.");
  }
  const auto bytes = to_srgb8(output, tone);
  OIIO::ImageSpec spec(output.width, output.height, 3, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", "sRGB");
  if (ext == ".png") {
    encode_and_write(path, spec, OIIO::TypeDesc::UINT8, bytes.data(), "png");
  } else {
    spec.attribute("Compression", "jpeg:" + std::to_string(std::clamp(jpeg_quality, 1, 100)));
    encode_and_write(path, spec, OIIO::TypeDesc::UINT8, bytes.data(), "jpeg");
  }
}

void write_instance_mask_png(const std::filesystem::path& path, const RenderOutput& output) {
  check_size(output, 1, output.instance_mask.size(), "instance mask");
  OIIO::ImageSpec spec(output.width, output.height, 1, OIIO::TypeDesc::UINT16);
  encode_and_write(path, spec, OIIO::TypeDesc::UINT16, output.instance_mask.data(), "png");
}

void write_binary_mask_png(const std::filesystem::path& path, const std::vector<std::uint8_t>& mask, int width,
                           int height) {
  if (width < 1 || height < 1 || mask.size() != static_cast<std::size_t>(width) * height) {
    throw Error("the mask for " + path.string() + " does not hold width × height values; pass a full-image mask.");
  }
  std::vector<std::uint8_t> bytes(mask.size());
  for (std::size_t i = 0; i < mask.size(); ++i) bytes[i] = mask[i] ? 255 : 0;
  OIIO::ImageSpec spec(width, height, 1, OIIO::TypeDesc::UINT8);
  encode_and_write(path, spec, OIIO::TypeDesc::UINT8, bytes.data(), "png");
}

void write_depth_exr(const std::filesystem::path& path, const RenderOutput& output, DepthKind kind) {
  const auto& depth = depth_of(output, kind);
  check_size(output, 1, depth.size(), "depth");
  OIIO::ImageSpec spec(output.width, output.height, 1, OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"Z"};
  spec.z_channel = 0;
  spec.attribute("compression", "zip");
  spec.attribute("ttool:depth", kind == DepthKind::z ? "z_mm" : "ray_mm");
  encode_and_write(path, spec, OIIO::TypeDesc::FLOAT, depth.data(), "openexr");
}

std::size_t write_depth_png(const std::filesystem::path& path, const RenderOutput& output, DepthKind kind,
                            double mm_per_unit) {
  if (!(mm_per_unit > 0.0) || !std::isfinite(mm_per_unit)) {
    throw Error("the depth scale for " + path.string() + " must be a positive number of mm per unit, e.g. 0.1.");
  }
  const auto& depth = depth_of(output, kind);
  check_size(output, 1, depth.size(), "depth");
  std::vector<std::uint16_t> units(depth.size(), 0);
  std::size_t unrepresentable = 0;
  for (std::size_t i = 0; i < depth.size(); ++i) {
    if (!(depth[i] > 0.0f)) continue;
    const double value = std::round(static_cast<double>(depth[i]) / mm_per_unit);
    if (value > 65535.0) {
      ++unrepresentable;
      continue;
    }
    units[i] = static_cast<std::uint16_t>(value);
  }
  OIIO::ImageSpec spec(output.width, output.height, 1, OIIO::TypeDesc::UINT16);
  encode_and_write(path, spec, OIIO::TypeDesc::UINT16, units.data(), "png");
  return unrepresentable;
}

}  // namespace ttool::render
