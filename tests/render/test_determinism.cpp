// Same scene, seed and options → the same bytes, whatever the thread count.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstring>

#include "render_fixtures.hpp"
#include "test_data.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/render/image_output.hpp"
#include "ttool/render/render.hpp"

namespace ttool::render {
namespace {

Scene test_scene() {
  Scene scene;  // procedural workshop environment
  scene.environment.procedural_seed = 4;
  SceneObject bit =
      test::object_at(make_cylinder(4.0, 60.0, 48), Eigen::Vector3d(-5.0, 0.0, 120.0), Conductor::steel(0.3f, 0.8f), 1);
  bit.world_from_model.rotate(Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitY()));
  bit.normals = ShadingNormals::smooth;
  scene.objects.push_back(bit);
  scene.objects.push_back(
      test::object_at(make_sphere(6.0, 32, 16), Eigen::Vector3d(15.0, -6.0, 110.0), PaintedMetal{}, 2));
  Diffuse wood;
  wood.wood = WoodGrain{};
  scene.objects.push_back(
      test::object_at(make_quad({-200, 20, 0}, {400, 0, 0}, {0, 0, 400}), Eigen::Vector3d::Zero(), wood, 0));
  scene.add_area_light({-30, -80, 60}, {60, 0, 0}, {0, 0, 60}, Rgb(5.0f, 5.0f, 5.0f));
  return scene;
}

RenderOutput render_with_threads(int threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  RenderOptions options;
  options.samples_per_pixel = 12;
  options.full_object_masks = true;
  options.tile_size = 8;
  return render_image(test_scene(), test::small_pinhole(80, 60), 1234, options);
}

template <typename T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

TEST(Determinism, OneAndTwoThreadsGiveIdenticalBytes) {
  const RenderOutput one = render_with_threads(1);
  const RenderOutput two = render_with_threads(2);
  EXPECT_TRUE(same_bytes(one.rgb, two.rgb));
  EXPECT_TRUE(same_bytes(one.instance_mask, two.instance_mask));
  EXPECT_TRUE(same_bytes(one.depth_z, two.depth_z));
  EXPECT_TRUE(same_bytes(one.depth_ray, two.depth_ray));
  ASSERT_EQ(one.full_masks.size(), 2u);
  EXPECT_TRUE(same_bytes(one.full_masks.at(1), two.full_masks.at(1)));
  const auto dir = ttool::test::scratch_dir("determinism");
  write_rgb_image(dir / "one.png", one);
  write_rgb_image(dir / "two.png", two);
  write_depth_exr(dir / "one.exr", one);
  write_depth_exr(dir / "two.exr", two);
  EXPECT_EQ(read_file(dir / "one.png"), read_file(dir / "two.png"));
  EXPECT_EQ(read_file(dir / "one.exr"), read_file(dir / "two.exr"));
  // The image is not trivially uniform: the objects and the light show up.
  double lo = 1e9;
  double hi = 0.0;
  for (float v : one.rgb) {
    lo = std::min<double>(lo, v);
    hi = std::max<double>(hi, v);
  }
  EXPECT_GT(hi - lo, 0.2);
}

TEST(Determinism, TheSeedChangesTheNoiseOnly) {
  RenderOptions options;
  options.samples_per_pixel = 4;
  const Scene scene = test_scene();
  const Camera camera = test::small_pinhole(48, 36);
  const RenderOutput a = render_image(scene, camera, 1, options);
  const RenderOutput b = render_image(scene, camera, 1, options);
  const RenderOutput c = render_image(scene, camera, 2, options);
  EXPECT_TRUE(same_bytes(a.rgb, b.rgb));
  EXPECT_FALSE(same_bytes(a.rgb, c.rgb));
  EXPECT_TRUE(same_bytes(a.instance_mask, c.instance_mask));
  EXPECT_TRUE(same_bytes(a.depth_z, c.depth_z));
}

}  // namespace
}  // namespace ttool::render
