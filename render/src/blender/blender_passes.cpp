// Reading the EXRs Cycles wrote for a frame: the beauty image and the multilayer label passes.
#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstring>
#include <string>

#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"
#include "ttool/render/blender_backend.hpp"

namespace ttool::render {
namespace {

struct ExrChannels {
  std::vector<std::string> names;
  std::vector<float> values;  // interleaved, names.size() per pixel
};

ExrChannels read_exr(const std::filesystem::path& path, int width, int height) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) {
    throw Error("cannot read the Blender image " + path.string() + " (" + OIIO::geterror() +
                "); render the frame again.");
  }
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width != width || spec.height != height) {
    throw Error("the Blender image " + path.string() + " is " + std::to_string(spec.width) + "x" +
                std::to_string(spec.height) + ", not the " + std::to_string(width) + "x" + std::to_string(height) +
                " of its job; render the frame again.");
  }
  ExrChannels out;
  out.names = spec.channelnames;
  out.values.resize(static_cast<std::size_t>(width) * height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, out.values.data())) {
    throw Error("cannot read the pixels of the Blender image " + path.string() + " (" + in->geterror() +
                "); render the frame again.");
  }
  return out;
}

// The channel whose name ends with `suffix` (Blender's multilayer names are
// "<view layer>.<pass>.<component>").
int channel(const ExrChannels& exr, const std::string& suffix, const std::filesystem::path& path) {
  for (std::size_t c = 0; c < exr.names.size(); ++c) {
    const std::string& n = exr.names[c];
    if (n == suffix || (n.size() > suffix.size() && n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0 &&
                        n[n.size() - suffix.size() - 1] == '.')) {
      return static_cast<int>(c);
    }
  }
  throw Error("the Blender image " + path.string() + " has no " + suffix +
              " channel; render it with render/blender/ttool_cycles.py of this ttool.");
}

std::uint16_t object_index(float value) {
  return static_cast<std::uint16_t>(std::clamp(std::lround(value), 0L, 65535L));
}

}  // namespace

std::vector<float> read_blender_rgb(const std::filesystem::path& exr, int width, int height) {
  const ExrChannels in = read_exr(exr, width, height);
  const int r = channel(in, "R", exr), g = channel(in, "G", exr), b = channel(in, "B", exr);
  const std::size_t n = in.names.size();
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  std::vector<float> rgb(3 * pixels);
  for (std::size_t i = 0; i < pixels; ++i) {
    rgb[3 * i] = in.values[n * i + r];
    rgb[3 * i + 1] = in.values[n * i + g];
    rgb[3 * i + 2] = in.values[n * i + b];
  }
  return rgb;
}

RenderOutput read_blender_labels(const std::filesystem::path& exr, int width, int height) {
  const ExrChannels in = read_exr(exr, width, height);
  const int index = channel(in, "IndexOB.X", exr), depth = channel(in, "Depth.Z", exr);
  const std::size_t n = in.names.size();
  RenderOutput out;
  out.width = width;
  out.height = height;
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  out.instance_mask.resize(pixels);
  out.depth_z.resize(pixels);
  for (std::size_t i = 0; i < pixels; ++i) {
    out.instance_mask[i] = object_index(in.values[n * i + index]);
    // Cycles writes 1e10 where the camera ray escapes; ours writes 0 for "no surface".
    const float z = in.values[n * i + depth];
    out.depth_z[i] = std::isfinite(z) && z < 1.0e9f ? z : 0.0f;
  }
  return out;
}

std::vector<std::uint8_t> read_blender_full_mask(const std::filesystem::path& exr, int width, int height,
                                                 std::uint16_t instance_id) {
  const ExrChannels in = read_exr(exr, width, height);
  const int index = channel(in, "IndexOB.X", exr);
  const std::size_t n = in.names.size();
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  std::vector<std::uint8_t> mask(pixels);
  for (std::size_t i = 0; i < pixels; ++i) mask[i] = object_index(in.values[n * i + index]) == instance_id ? 1 : 0;
  return mask;
}

namespace {

std::vector<float> read_f32(const std::filesystem::path& path, std::size_t count) {
  const std::string bytes = read_file(path);
  if (bytes.size() != count * sizeof(float)) {
    throw Error("the Blender label file " + path.string() + " holds " + std::to_string(bytes.size()) + " bytes, not " +
                std::to_string(count * sizeof(float)) + "; render the frame again.");
  }
  std::vector<float> values(count);
  std::memcpy(values.data(), bytes.data(), bytes.size());
  return values;
}

}  // namespace

RenderOutput read_blender_ray_labels(const std::filesystem::path& f32, int width, int height) {
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  const std::vector<float> values = read_f32(f32, 2 * pixels);
  RenderOutput out;
  out.width = width;
  out.height = height;
  out.instance_mask.resize(pixels);
  out.depth_z.resize(pixels);
  for (std::size_t i = 0; i < pixels; ++i) {
    out.instance_mask[i] = object_index(values[2 * i]);
    out.depth_z[i] = values[2 * i + 1];
  }
  return out;
}

std::vector<std::uint8_t> read_blender_ray_full_mask(const std::filesystem::path& f32, int width, int height) {
  const std::vector<float> values = read_f32(f32, static_cast<std::size_t>(width) * height);
  std::vector<std::uint8_t> mask(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) mask[i] = values[i] > 0.5f ? 1 : 0;
  return mask;
}

std::vector<float> camera_pixel_rays(const Camera& camera) {
  std::vector<float> rays(static_cast<std::size_t>(camera.width()) * camera.height() * 3, 0.0f);
  for (int y = 0; y < camera.height(); ++y) {
    for (int x = 0; x < camera.width(); ++x) {
      if (const auto ray = camera.unproject(Eigen::Vector2d(x, y))) {
        const std::size_t i = (static_cast<std::size_t>(y) * camera.width() + x) * 3;
        for (int c = 0; c < 3; ++c) rays[i + c] = static_cast<float>((*ray)[c]);
      }
    }
  }
  return rays;
}

}  // namespace ttool::render
