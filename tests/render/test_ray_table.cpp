// The ray table against the core camera model: every pixel's ray must project back onto the
// position it was made for.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "render_fixtures.hpp"
#include "test_data.hpp"
#include "ttool/render/ray_table.hpp"
#include "ttool/render/sample_stream.hpp"

namespace ttool::render {
namespace {

struct ReprojectionError {
  double centre_max = 0.0;
  double jitter_max = 0.0;
  int valid = 0;
};

// Projects each pixel's centre ray, and rays at 4 sub-pixel offsets, back through the camera.
ReprojectionError measure(const Camera& camera) {
  const RayTable table(camera);
  ReprojectionError e;
  for (int y = 0; y < camera.height(); ++y) {
    for (int x = 0; x < camera.width(); ++x) {
      if (!table.valid(x, y)) continue;
      ++e.valid;
      const Eigen::Vector3d ray = table.centre_ray(x, y).cast<double>();
      const auto pixel = camera.project(250.0 * ray);
      if (!pixel) {
        e.centre_max = 1e9;
        continue;
      }
      e.centre_max = std::max(e.centre_max, (*pixel - Eigen::Vector2d(x, y)).norm());
      for (int s = 0; s < 4; ++s) {
        const Eigen::Vector2d offset = pixel_jitter(7, static_cast<std::uint64_t>(y) * camera.width() + x, s);
        const auto jittered = table.ray(x, y, offset);
        if (!jittered) continue;
        const auto landed = camera.project(250.0 * jittered->cast<double>());
        if (!landed) {
          e.jitter_max = 1e9;
          continue;
        }
        e.jitter_max = std::max(e.jitter_max, (*landed - Eigen::Vector2d(x, y) - offset).norm());
      }
    }
  }
  return e;
}

TEST(RayTable, PinholeRaysReprojectOntoTheirPixels) {
  const Camera camera = Camera::pinhole(640, 480, 500.0, 505.0, 319.2, 241.7);
  const auto e = measure(camera);
  EXPECT_EQ(e.valid, 640 * 480);
  EXPECT_LT(e.centre_max, 0.05);
  EXPECT_LT(e.jitter_max, 0.05);
  RecordProperty("centre_max_px", std::to_string(e.centre_max));
  RecordProperty("jitter_max_px", std::to_string(e.jitter_max));
}

TEST(RayTable, RealTtoolCalibrationRaysReprojectOntoTheirPixels) {
  TTOOL_REAL_DATA_OR_SKIP(data);
  const Camera camera = test::ttool_camera(data);
  ASSERT_EQ(camera.model(), CameraModel::RadialTangential);
  const auto e = measure(camera);
  std::cout << "TTool radtan 1280x720: valid " << e.valid << " px, centre error " << e.centre_max
            << " px, sub-pixel error " << e.jitter_max << " px\n";
  EXPECT_GT(e.valid, 1280 * 720 * 9 / 10);
  EXPECT_LT(e.centre_max, 0.05);
  EXPECT_LT(e.jitter_max, 0.05);
}

TEST(RayTable, SyntheticFisheyeRaysReprojectAndCornersAreOutsideTheField) {
  const Camera camera = test::synthetic_fisheye();
  const auto e = measure(camera);
  std::cout << "fisheye 320x240: valid " << e.valid << " px, centre error " << e.centre_max << " px, sub-pixel error "
            << e.jitter_max << " px\n";
  EXPECT_LT(e.centre_max, 0.05);
  EXPECT_LT(e.jitter_max, 0.05);
  const RayTable table(camera);
  EXPECT_FALSE(table.valid(0, 0));
  EXPECT_FALSE(table.valid(319, 239));
  EXPECT_TRUE(table.valid(160, 120));
  EXPECT_LT(e.valid, 320 * 240);
  // The invalid pixels are exactly those the camera refuses to unproject.
  for (int y = 0; y < camera.height(); y += 7) {
    for (int x = 0; x < camera.width(); x += 7) {
      EXPECT_EQ(table.valid(x, y), camera.unproject(Eigen::Vector2d(x, y)).has_value()) << x << "," << y;
    }
  }
}

}  // namespace
}  // namespace ttool::render
