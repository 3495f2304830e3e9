// Files written from a RenderOutput read back with the values and units docs/formats/render-output.md promises.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>

#include "test_data.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"
#include "ttool/render/image_output.hpp"

namespace ttool::render {
namespace {

RenderOutput synthetic_output() {
  RenderOutput out;
  out.width = 7;
  out.height = 5;
  const std::size_t n = 35;
  out.rgb.resize(n * 3);
  out.instance_mask.resize(n);
  out.depth_z.resize(n);
  out.depth_ray.resize(n);
  out.valid.assign(n, 1);
  for (std::size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) out.rgb[i * 3 + c] = 0.05f * static_cast<float>(i) + 0.1f * c;
    out.instance_mask[i] = static_cast<std::uint16_t>(i % 4 == 0 ? 0 : 1000 + i);
    out.depth_z[i] = out.instance_mask[i] ? 123.456f + static_cast<float>(i) : 0.0f;
    out.depth_ray[i] = out.depth_z[i] * 1.01f;
  }
  out.depth_z[34] = 7000.0f;  // beyond 16 bits at 0.1 mm
  return out;
}

template <typename T>
std::vector<T> read_back(const std::filesystem::path& path, int expected_channels, OIIO::TypeDesc type,
                         OIIO::TypeDesc expected_file_type) {
  auto in = OIIO::ImageInput::open(path.string());
  EXPECT_TRUE(in) << OIIO::geterror();
  if (!in) return {};
  const OIIO::ImageSpec& spec = in->spec();
  EXPECT_EQ(spec.nchannels, expected_channels);
  EXPECT_EQ(spec.format, expected_file_type);
  std::vector<T> values(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
  EXPECT_TRUE(in->read_image(0, 0, 0, spec.nchannels, type, values.data()));
  return values;
}

TEST(ImageOutput, SrgbConversionOfKnownValues) {
  RenderOutput out;
  out.width = 4;
  out.height = 1;
  out.rgb = {0.0f, 0.0f, 0.0f, 1.0f, 1.0f, 1.0f, 0.5f, 0.5f, 0.5f, 0.0031308f, 2.0f, 0.25f};
  const auto clip = to_srgb8(out, {0.0f, ToneCurve::clip});
  EXPECT_EQ(clip[0], 0);
  EXPECT_EQ(clip[3], 255);
  EXPECT_EQ(clip[6], 188);   // 255 · (1.055 · 0.5^(1/2.4) − 0.055) = 187.5
  EXPECT_EQ(clip[9], 10);    // the linear segment: 255 · 12.92 · 0.0031308 = 10.3
  EXPECT_EQ(clip[10], 255);  // clipped
  const auto brighter = to_srgb8(out, {1.0f, ToneCurve::clip});
  EXPECT_EQ(brighter[11], 188);  // 0.25 · 2^1 = 0.5
  const auto film = to_srgb8(out, {0.0f, ToneCurve::filmic});
  EXPECT_LT(film[10], 255);  // the filmic shoulder keeps 2.0 below white
  EXPECT_GT(film[10], film[3]);
}

TEST(ImageOutput, MasksAndDepthReadBackExactly) {
  const RenderOutput out = synthetic_output();
  const auto dir = ttool::test::scratch_dir("image_output");
  write_instance_mask_png(dir / "mask.png", out);
  const auto mask = read_back<std::uint16_t>(dir / "mask.png", 1, OIIO::TypeDesc::UINT16, OIIO::TypeDesc::UINT16);
  EXPECT_EQ(mask, out.instance_mask);

  write_depth_exr(dir / "depth.exr", out, DepthKind::ray);
  const auto depth = read_back<float>(dir / "depth.exr", 1, OIIO::TypeDesc::FLOAT, OIIO::TypeDesc::FLOAT);
  EXPECT_EQ(depth, out.depth_ray);

  const std::size_t dropped = write_depth_png(dir / "depth.png", out, DepthKind::z, 0.1);
  EXPECT_EQ(dropped, 1u);
  const auto units = read_back<std::uint16_t>(dir / "depth.png", 1, OIIO::TypeDesc::UINT16, OIIO::TypeDesc::UINT16);
  ASSERT_EQ(units.size(), out.depth_z.size());
  for (std::size_t i = 0; i + 1 < units.size(); ++i) {
    EXPECT_EQ(units[i], static_cast<std::uint16_t>(std::lround(out.depth_z[i] / 0.1))) << i;
  }
  EXPECT_EQ(units.back(), 0);  // 7000 mm does not fit: written as unknown

  const auto binary = out.visible_mask(1005);
  write_binary_mask_png(dir / "object.png", binary, out.width, out.height);
  const auto object = read_back<std::uint8_t>(dir / "object.png", 1, OIIO::TypeDesc::UINT8, OIIO::TypeDesc::UINT8);
  for (std::size_t i = 0; i < object.size(); ++i) EXPECT_EQ(object[i], i == 5 ? 255 : 0) << i;
}

TEST(ImageOutput, ColourFilesHoldTheRenderedValues) {
  const RenderOutput out = synthetic_output();
  const auto dir = ttool::test::scratch_dir("image_output_rgb");
  write_rgb_image(dir / "linear.exr", out);
  EXPECT_EQ(read_back<float>(dir / "linear.exr", 3, OIIO::TypeDesc::FLOAT, OIIO::TypeDesc::FLOAT), out.rgb);
  const ToneMapping tone{0.5f, ToneCurve::reinhard};
  write_rgb_image(dir / "image.png", out, tone);
  EXPECT_EQ(read_back<std::uint8_t>(dir / "image.png", 3, OIIO::TypeDesc::UINT8, OIIO::TypeDesc::UINT8),
            to_srgb8(out, tone));
  write_rgb_image(dir / "image.jpg", out, tone, 98);
  const auto jpeg = read_back<std::uint8_t>(dir / "image.jpg", 3, OIIO::TypeDesc::UINT8, OIIO::TypeDesc::UINT8);
  const auto exact = to_srgb8(out, tone);
  double error = 0.0;
  for (std::size_t i = 0; i < exact.size(); ++i) error += std::abs(jpeg[i] - exact[i]);
  EXPECT_LT(error / exact.size(), 4.0);
  // Writing again gives the same bytes.
  write_rgb_image(dir / "again.png", out, tone);
  EXPECT_EQ(read_file(dir / "image.png"), read_file(dir / "again.png"));
}

TEST(ImageOutput, UnknownExtensionIsRefused) {
  const RenderOutput out = synthetic_output();
  const auto dir = ttool::test::scratch_dir("image_output_bad");
  EXPECT_THROW(write_rgb_image(dir / "image.bmp", out), Error);
  EXPECT_THROW(write_depth_png(dir / "d.png", out, DepthKind::z, 0.0), Error);
}

}  // namespace
}  // namespace ttool::render
