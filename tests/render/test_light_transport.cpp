// Light transport against closed-form answers: furnaces and an area light over a plane.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "render_fixtures.hpp"
#include "ttool/render/render.hpp"

namespace ttool::render {
namespace {

// Mean over the pixels whose whole 3 × 3 neighbourhood sees the object, so that no
// antialiased edge pixel mixes in the background.
double mean_over(const RenderOutput& out, std::uint16_t id, int channel) {
  double sum = 0.0;
  int n = 0;
  for (int y = 1; y + 1 < out.height; ++y) {
    for (int x = 1; x + 1 < out.width; ++x) {
      bool inside = true;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) inside = inside && out.instance_mask[(y + dy) * out.width + x + dx] == id;
      }
      if (!inside) continue;
      sum += out.rgb[(static_cast<std::size_t>(y) * out.width + x) * 3 + channel];
      ++n;
    }
  }
  EXPECT_GT(n, 50);
  return n ? sum / n : -1.0;
}

// A convex Lambertian object in a uniform environment of radiance 1 reflects exactly its albedo.
TEST(LightTransport, DiffuseFurnace) {
  Scene scene = test::empty_scene(1.0f);
  Diffuse d;
  d.albedo = Rgb(0.8f, 0.8f, 0.8f);
  d.specular = 0.0f;
  scene.objects.push_back(test::object_at(make_sphere(20.0, 64, 32), {0.0, 0.0, 120.0}, d, 1));
  RenderOptions options;
  options.samples_per_pixel = 32;
  const RenderOutput out = render_image(scene, test::small_pinhole(64, 48), 8, options);
  const double mean = mean_over(out, 1, 1);
  std::cout << "diffuse furnace: " << mean << " (expected 0.8)\n";
  EXPECT_NEAR(mean, 0.8, 0.01);
}

// A smooth perfect mirror (F = 1) reflects the uniform environment almost unchanged.
TEST(LightTransport, MirrorFurnace) {
  Scene scene = test::empty_scene(1.0f);
  Conductor mirror;
  mirror.eta = Rgb(1.0f, 1.0f, 1.0f);
  mirror.k = Rgb(1e4f, 1e4f, 1e4f);
  mirror.roughness = 0.05f;
  scene.objects.push_back(test::object_at(make_sphere(20.0, 64, 32), {0.0, 0.0, 120.0}, mirror, 1));
  scene.objects.back().normals = ShadingNormals::smooth;
  RenderOptions options;
  options.samples_per_pixel = 16;
  const RenderOutput out = render_image(scene, test::small_pinhole(64, 48), 8, options);
  const double mean = mean_over(out, 1, 1);
  std::cout << "mirror furnace: " << mean << " (expected ~1)\n";
  EXPECT_GT(mean, 0.97);
  EXPECT_LT(mean, 1.005);
}

// Irradiance below the centre of an s × s emitter at height h, parallel to the receiver:
// four corner rectangles, each with the configuration factor of a rectangle over its corner.
double irradiance_below_square(double radiance, double s, double h) {
  const double a = 0.5 * s / h;
  const double f = (a / std::sqrt(1 + a * a) * std::atan(a / std::sqrt(1 + a * a))) / M_PI;  // two equal terms / 2π
  return radiance * M_PI * 4.0 * f;
}

TEST(LightTransport, AreaLightOverALambertianPlane) {
  Scene scene = test::empty_scene(0.0f);
  Diffuse floor;
  floor.albedo = Rgb(0.5f, 0.5f, 0.5f);
  floor.specular = 0.0f;
  // World z up: the floor at z = 0, the light 100 mm above it facing down.
  scene.objects.push_back(
      test::object_at(make_quad({-500, -500, 0}, {1000, 0, 0}, {0, 1000, 0}), Eigen::Vector3d::Zero(), floor, 1));
  const double s = 80.0;
  const double h = 100.0;
  scene.add_area_light({-s / 2, -s / 2, h}, {0, s, 0}, {s, 0, 0}, Rgb(4.0f, 4.0f, 4.0f));
  // Camera 300 mm to the side, 60 mm up, looking at the origin (below the light).
  const Eigen::Vector3d eye(300.0, 0.0, 60.0);
  const Eigen::Vector3d forward = (-eye).normalized();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Matrix3d r;
  r.col(0) = right;
  r.col(1) = down;
  r.col(2) = forward;
  scene.world_from_camera = Eigen::Translation3d(eye) * Eigen::Isometry3d(r);
  RenderOptions options;
  options.samples_per_pixel = 256;
  const Camera camera = Camera::pinhole(33, 33, 400.0, 400.0, 16.0, 16.0);  // ~0.8 mm per pixel on the floor
  const RenderOutput out = render_image(scene, camera, 5, options);
  const double expected = 0.5 / M_PI * irradiance_below_square(4.0, s, h);
  const double got = out.rgb[(16 * 33 + 16) * 3 + 1];
  std::cout << "area light: radiance " << got << ", closed form " << expected << "\n";
  EXPECT_EQ(out.instance_mask[16 * 33 + 16], 1);
  EXPECT_NEAR(got, expected, 0.03 * expected);
}

}  // namespace
}  // namespace ttool::render
