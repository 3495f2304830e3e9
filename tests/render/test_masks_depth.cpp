// Masks, depth and the valid field agree with each other and with the geometry.
#include <gtest/gtest.h>

#include <cmath>

#include "render_fixtures.hpp"
#include "ttool/render/render.hpp"

namespace ttool::render {
namespace {

TEST(MasksDepth, MaskIsNonZeroExactlyWhereDepthIs) {
  Scene scene = test::empty_scene(0.5f);
  scene.objects.push_back(
      test::object_at(make_sphere(10.0, 48, 24), {0.0, 0.0, 150.0}, Conductor::chrome(0.1f, 0.0f), 1));
  SceneObject bar = test::object_at(make_cylinder(3.0, 80.0, 32), {-40.0, 5.0, 130.0}, Conductor::steel(0.3f, 0.5f), 2);
  bar.world_from_model.rotate(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));
  scene.objects.push_back(bar);
  RenderOptions options;
  options.samples_per_pixel = 1;
  options.full_object_masks = true;
  const RenderOutput out = render_image(scene, test::small_pinhole(120, 90), 3, options);
  int object_pixels = 0;
  int occluded_pixels = 0;
  for (std::size_t i = 0; i < out.instance_mask.size(); ++i) {
    EXPECT_EQ(out.instance_mask[i] > 0, out.depth_z[i] > 0.0f) << i;
    EXPECT_EQ(out.depth_z[i] > 0.0f, out.depth_ray[i] > 0.0f) << i;
    EXPECT_LE(out.depth_z[i], out.depth_ray[i] + 1e-4f);
    object_pixels += out.instance_mask[i] > 0 ? 1 : 0;
    // Silhouettes ignore occluders: they contain the visible pixels, and the bar hides part of
    // the sphere.
    const bool sphere_visible = out.instance_mask[i] == 1;
    const bool sphere_full = out.full_masks.at(1)[i] == 1;
    EXPECT_TRUE(!sphere_visible || sphere_full);
    if (sphere_full && out.instance_mask[i] == 2) ++occluded_pixels;
  }
  const auto visible = out.visible_mask(2);
  for (std::size_t i = 0; i < visible.size(); ++i) EXPECT_EQ(visible[i] == 1, out.instance_mask[i] == 2);
  EXPECT_GT(object_pixels, 300);
  EXPECT_GT(occluded_pixels, 20);
}

TEST(MasksDepth, FrontoParallelPlaneHasConstantZDepth) {
  Scene scene = test::empty_scene(1.0f);
  scene.objects.push_back(
      test::object_at(make_quad({-2000, -2000, 0}, {4000, 0, 0}, {0, 4000, 0}), {0.0, 0.0, 500.0}, Diffuse{}, 5));
  RenderOptions options;
  options.samples_per_pixel = 1;
  const Camera camera = test::small_pinhole(64, 48);
  const RenderOutput out = render_image(scene, camera, 1, options);
  for (int y = 0; y < 48; ++y) {
    for (int x = 0; x < 64; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * 64 + x;
      EXPECT_NEAR(out.depth_z[i], 500.0f, 1e-3f);
      const auto ray = camera.unproject(Eigen::Vector2d(x, y));
      EXPECT_NEAR(out.depth_ray[i], 500.0 / ray->z(), 2e-3);
      EXPECT_EQ(out.instance_mask[i], 5);
    }
  }
}

TEST(MasksDepth, PixelsOutsideTheFieldAreBlackWithoutMaskOrDepth) {
  Scene scene = test::empty_scene(2.0f);
  // A glowing sphere around the camera fills its whole field, even beyond 180°.
  scene.objects.push_back(
      test::object_at(make_sphere(400.0, 64, 32), Eigen::Vector3d::Zero(), Emitter{{1.0f, 1.0f, 1.0f}, true}, 7));
  RenderOptions options;
  options.samples_per_pixel = 2;
  const Camera camera = test::synthetic_fisheye();
  const RenderOutput out = render_image(scene, camera, 1, options);
  int outside = 0;
  for (int y = 0; y < camera.height(); ++y) {
    for (int x = 0; x < camera.width(); ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * camera.width() + x;
      const bool in_field = camera.unproject(Eigen::Vector2d(x, y)).has_value();
      EXPECT_EQ(out.valid[i], in_field ? 1 : 0);
      if (in_field) {
        // Inside a sphere around the camera every valid pixel sees it.
        EXPECT_EQ(out.instance_mask[i], 7);
        EXPECT_FLOAT_EQ(out.rgb[i * 3], 1.0f);
        continue;
      }
      ++outside;
      EXPECT_EQ(out.instance_mask[i], 0);
      EXPECT_EQ(out.depth_z[i], 0.0f);
      EXPECT_EQ(out.depth_ray[i], 0.0f);
      EXPECT_EQ(out.rgb[i * 3], 0.0f);
    }
  }
  EXPECT_GT(outside, 1000);
}

TEST(MasksDepth, HiddenEnvironmentLeavesTheBackgroundBlackButLightsTheObject) {
  Scene scene = test::empty_scene(1.0f, false);
  scene.objects.push_back(test::object_at(make_sphere(10.0, 32, 16), {0.0, 0.0, 100.0}, Diffuse{}, 1));
  RenderOptions options;
  options.samples_per_pixel = 8;
  const RenderOutput out = render_image(scene, test::small_pinhole(48, 36), 2, options);
  double lit = 0.0;
  for (std::size_t i = 0; i < out.instance_mask.size(); ++i) {
    if (out.instance_mask[i] == 0 && out.depth_z[i] == 0.0f) {
      // Background pixels may only pick up the sphere's edge through antialiasing.
      const int x = static_cast<int>(i % 48);
      const int y = static_cast<int>(i / 48);
      if (std::abs(x - 23.5) > 12 || std::abs(y - 17.5) > 12) {
        EXPECT_EQ(out.rgb[i * 3], 0.0f);
      }
    } else {
      lit += out.rgb[i * 3 + 1];
    }
  }
  EXPECT_GT(lit, 10.0);
}

}  // namespace
}  // namespace ttool::render
