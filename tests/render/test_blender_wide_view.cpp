// The wide-pinhole remap the Blender backend uses for distorted cameras, measured with our own
// renderer so that only the remap differs: a scene rendered directly through TTool's
// radial–tangential camera against the same scene rendered through the wider pinhole view and
// remapped. No Blender needed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

#include "ttool/core/error.hpp"
#include "ttool/render/blender_wide_view.hpp"
#include "ttool/render/image_output.hpp"
#include "ttool/render/render.hpp"
#include "ttool/render/shapes.hpp"

namespace tr = ttool::render;

namespace {

tr::Diffuse diffuse(const tr::Rgb& albedo) {
  tr::Diffuse d;
  d.albedo = albedo;
  return d;
}

ttool::Camera ttool_camera_160() {
  return ttool::Camera::radial_tangential(1280, 720, 561.797, 561.460, 643.494, 344.306,
                                          {-0.247763, 0.0745897, 0.000200104, 0.000234762, -0.0105101})
      .cropped(280, 0, 720, 720)
      .resized(160, 160);
}

tr::Scene test_scene() {
  tr::Scene scene;
  auto sky = std::make_shared<tr::Image>(64, 32);
  for (int y = 0; y < 32; ++y) {
    for (int x = 0; x < 64; ++x) sky->set_pixel(x, y, tr::Rgb(0.2f + 0.6f * y / 31.0f, 0.5f, 0.8f - 0.5f * x / 63.0f));
  }
  scene.environment.image = sky;
  tr::SceneObject sphere;
  sphere.mesh = std::make_shared<const ttool::TriangleMesh>(tr::make_sphere(60.0, 96, 48));
  sphere.world_from_model = Eigen::Translation3d(-40.0, 20.0, 260.0);
  sphere.material = diffuse(tr::Rgb(0.7f, 0.5f, 0.3f));
  sphere.normals = tr::ShadingNormals::smooth;
  sphere.instance_id = 1;
  scene.objects.push_back(sphere);
  tr::SceneObject rod;  // crosses the image towards the corner, where the distortion is strongest
  rod.mesh = std::make_shared<const ttool::TriangleMesh>(tr::make_cylinder(8.0, 400.0, 32));
  rod.world_from_model = Eigen::Translation3d(60.0, 40.0, 120.0) * Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -1, 0).normalized());
  rod.material = diffuse(tr::Rgb(0.3f, 0.6f, 0.4f));
  rod.normals = tr::ShadingNormals::smooth;
  rod.instance_id = 2;
  scene.objects.push_back(rod);
  return scene;
}


}  // namespace

TEST(BlenderWideView, PinholeIsRenderedDirectly) {
  const auto camera = ttool::Camera::pinhole(160, 120, 200.0, 210.0, 80.0, 60.0);
  const tr::WidePinholeView view = tr::wide_pinhole_view(camera);
  EXPECT_TRUE(view.is_identity);
  EXPECT_EQ(view.pinhole, camera);
}

TEST(BlenderWideView, CoversTheDistortedField) {
  const auto camera = ttool_camera_160();
  const tr::WidePinholeView view = tr::wide_pinhole_view(camera);
  EXPECT_FALSE(view.is_identity);
  // Every pixel corner's ray lands inside the pinhole view, at least 1.5 px from its border.
  double closest = 1e9;
  for (int y = 0; y <= camera.height(); ++y) {
    for (int x = 0; x <= camera.width(); ++x) {
      const auto ray = camera.unproject(Eigen::Vector2d(x - 0.5, y - 0.5));
      ASSERT_TRUE(ray);
      const auto p = view.pinhole.project(*ray);
      ASSERT_TRUE(p);
      closest = std::min({closest, p->x() + 0.5, p->y() + 0.5, view.pinhole.width() - 0.5 - p->x(),
                          view.pinhole.height() - 0.5 - p->y()});
    }
  }
  std::cout << "wide pinhole " << view.pinhole.width() << "x" << view.pinhole.height()
            << " for 160x160, closest corner ray " << closest << " px from the border\n";
  EXPECT_GE(closest, 1.5);
}

TEST(BlenderWideView, WideFisheyeIsRefused) {
  const auto fisheye = ttool::Camera::fisheye(640, 480, 160.0, 160.0, 319.5, 239.5, {0.0, 0.0, 0.0, 0.0});
  try {
    tr::wide_pinhole_view(fisheye);
    FAIL() << "a 120° fisheye has no sensible pinhole view";
  } catch (const ttool::Error& e) {
    EXPECT_NE(std::string(e.what()).find("--backend embree"), std::string::npos) << e.what();
  }
}

TEST(BlenderWideView, RemapMatchesDirectRadialTangentialRender) {
  const auto camera = ttool_camera_160();
  const tr::Scene scene = test_scene();
  tr::RenderOptions options;
  options.samples_per_pixel = 64;
  options.max_bounces = 2;
  options.full_object_masks = true;
  const tr::RenderOutput direct = tr::render_image(scene, camera, 3, options);
  const tr::WidePinholeView view = tr::wide_pinhole_view(camera);
  tr::WideViewImages images;
  images.rgb = tr::render_image(scene, view.pinhole, 3, options).rgb;
  images.labels = direct;  // the labels come from the camera's own rays (Blender ray casts); only RGB is remapped
  const tr::RenderOutput remapped = tr::remap_wide_view(camera, view, images);

  const auto a = tr::to_srgb8(direct);
  const auto b = tr::to_srgb8(remapped);
  double squared = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) squared += std::pow(double(a[i]) - double(b[i]), 2);
  const double rmse = std::sqrt(squared / a.size());
  // The same comparison between two direct renders with different seeds: the noise floor.
  const auto c = tr::to_srgb8(tr::render_image(scene, camera, 4, options));
  double noise = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) noise += std::pow(double(a[i]) - double(c[i]), 2);
  noise = std::sqrt(noise / a.size());
  std::cout << "remap vs direct radtan, 160x160, 64 spp: sRGB RMSE " << rmse << " levels; two direct renders "
            << noise << " levels\n";
  // Measured 1.30 against a noise floor of 0.89: the bilinear remap adds ~0.95 levels RMS.
  EXPECT_LT(rmse, 2.0);
  EXPECT_EQ(remapped.instance_mask, direct.instance_mask);
  double depth_ray_worst = 0.0;  // depth_ray recomputed from depth_z and the pixel's ray
  for (std::size_t p = 0; p < direct.depth_ray.size(); ++p) {
    depth_ray_worst = std::max(depth_ray_worst, double(std::abs(direct.depth_ray[p] - remapped.depth_ray[p])));
  }
  EXPECT_LT(depth_ray_worst, 0.01);
  EXPECT_EQ(remapped.valid, direct.valid);
}
