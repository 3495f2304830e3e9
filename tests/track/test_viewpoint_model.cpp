// The sparse viewpoint model: geodesic views, contour points on the surface, normals pointing
// out of the silhouette, and a file format that round-trips byte for byte.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <chrono>
#include <cmath>

#include "synthetic_scene.hpp"
#include "test_data.hpp"
#include "ttool/core/error.hpp"
#include "ttool/render/prepared_scene.hpp"
#include "ttool/render/ray_table.hpp"
#include "ttool/render/render.hpp"
#include "ttool/track/viewpoint_model.hpp"

namespace {

using namespace ttool;

TEST(GeodesicSphere, HasTheIcosahedralCountsAndUnitVertices) {
  EXPECT_EQ(track::geodesic_view_count(4), 2562);
  for (int n : {0, 2, 4}) {
    const auto v = track::geodesic_sphere(n);
    ASSERT_EQ(static_cast<int>(v.size()), track::geodesic_view_count(n));
    for (const auto& d : v) EXPECT_NEAR(d.norm(), 1.0, 1e-12);
  }
  // Neighbouring views of the 2,562-view sphere are about 4 degrees apart.
  const auto v = track::geodesic_sphere(4);
  double worst = 0.0;
  for (std::size_t i = 0; i < v.size(); i += 97) {
    double nearest = M_PI;
    for (std::size_t j = 0; j < v.size(); ++j)
      if (j != i) nearest = std::min(nearest, std::acos(std::clamp(v[i].dot(v[j]), -1.0, 1.0)));
    worst = std::max(worst, nearest);
  }
  EXPECT_LT(worst * 180.0 / M_PI, 5.0);
}

// Distance of a point to the spade bit's surface: shank cylinder r = 4 (z 0..60) or paddle box.
double distance_to_spade_bit(const Eigen::Vector3d& p) {
  auto box = [&](Eigen::Vector3d lo, Eigen::Vector3d hi) {
    const Eigen::Vector3d q = p.cwiseMax(lo).cwiseMin(hi);
    const double outside = (p - q).norm();
    if (outside > 0.0) return outside;
    return std::min({p.x() - lo.x(), hi.x() - p.x(), p.y() - lo.y(), hi.y() - p.y(), p.z() - lo.z(), hi.z() - p.z()});
  };
  const double r = std::hypot(p.x(), p.y());
  double cylinder;
  if (p.z() >= 0.0 && p.z() <= 60.0) cylinder = std::min(std::abs(r - 4.0), r < 4.0 ? std::min(p.z(), 60.0 - p.z()) : 1e9);
  else cylinder = std::hypot(std::max(0.0, r - 4.0), p.z() < 0.0 ? -p.z() : p.z() - 60.0);
  return std::min(cylinder, box({-11.0, -1.2, 55.0}, {11.0, 1.2, 95.0}));
}

TEST(ViewpointModel, ContourPointsLieOnTheSurfaceWithNormalsAcrossTheView) {
  const auto& model = test::spade_bit_model();
  ASSERT_EQ(model.views.size(), 2562u);
  EXPECT_NEAR(model.centre_mm.z(), 47.5, 1e-9);
  double sum = 0.0, worst_perp = 0.0;
  std::size_t count = 0;
  for (const auto& view : model.views) {
    ASSERT_EQ(view.points.size(), 200u);
    for (const auto& p : view.points) {
      sum += distance_to_spade_bit(p.position.cast<double>());
      ++count;
      EXPECT_NEAR(p.normal.norm(), 1.0f, 1e-4f);
      // Normals are perpendicular to the ray from the view's camera to the point.
      const Eigen::Vector3d camera = model.centre_mm + model.sphere_radius_mm * view.direction.cast<double>();
      const Eigen::Vector3d ray = (p.position.cast<double>() - camera).normalized();
      worst_perp = std::max(worst_perp, std::abs(ray.dot(p.normal.cast<double>())));
      EXPECT_GT(p.foreground_distance, 0.0f);
      EXPECT_GE(p.background_distance, 0.0f);
    }
  }
  const double mean = sum / static_cast<double>(count);
  std::printf("[ metrics  ] mean contour point distance to the surface %.3f mm over %zu points\n", mean, count);
  // 300-pixel views of a 98 mm bounding sphere: about 0.5 mm per pixel at the model.
  EXPECT_LT(mean, 0.25);
  EXPECT_LT(worst_perp, 1e-5);
}

bool inside_spade_bit(const Eigen::Vector3d& p) {
  const bool shank = std::hypot(p.x(), p.y()) < 4.0 && p.z() > 0.0 && p.z() < 60.0;
  const bool paddle = std::abs(p.x()) < 11.0 && std::abs(p.y()) < 1.2 && p.z() > 55.0 && p.z() < 95.0;
  return shank || paddle;
}

TEST(ViewpointModel, NormalsPointOutOfTheSilhouette) {
  // At a silhouette the contour normal is the surface normal: half a millimetre along it leaves
  // the solid, half a millimetre against it enters it.
  const auto& model = test::spade_bit_model();
  int right = 0, total = 0;
  for (const auto& view : model.views) {
    for (const auto& p : view.points) {
      const Eigen::Vector3d x = p.position.cast<double>(), n = p.normal.cast<double>();
      if (!inside_spade_bit(x + 0.5 * n) && inside_spade_bit(x - 0.5 * n)) ++right;
      ++total;
    }
  }
  const double fraction = static_cast<double>(right) / total;
  std::printf("[ metrics  ] %.4f of contour normals point out of the solid\n", fraction);
  // Points within half a millimetre of a corner may miss either side.
  EXPECT_GT(fraction, 0.97);
}

TEST(ViewpointModel, FileRoundTripsByteForByteAndBuildsDeterministically) {
  track::ViewpointModelOptions options;
  options.sphere_subdivisions = 1;
  options.points_per_view = 50;
  const auto a = track::build_viewpoint_model(test::spade_bit_mesh(), options);
  const auto b = track::build_viewpoint_model(test::spade_bit_mesh(), options);
  const std::string bytes = track::to_tracker_model_bytes(a);
  EXPECT_EQ(bytes, track::to_tracker_model_bytes(b));
  // Header 8 + 5·4 + 6·8 + 64 bytes; each view 16 bytes plus 48 per point.
  EXPECT_EQ(bytes.size(), 140u + 42u * (16u + 50u * 48u));

  const auto dir = test::scratch_dir("tracker_model");
  track::write_tracker_model(a, dir / "m.bin");
  const auto back = track::read_tracker_model(dir / "m.bin");
  EXPECT_EQ(track::to_tracker_model_bytes(back), bytes);
  EXPECT_EQ(back.views[5].points[7].position, a.views[5].points[7].position);

  EXPECT_THROW(track::tracker_model_from_bytes(bytes.substr(0, bytes.size() - 3), "cut.bin"), Error);
  EXPECT_THROW(track::tracker_model_from_bytes("not a model", "junk.bin"), Error);
  try {
    track::tracker_model_from_bytes(bytes.substr(0, 100), "cut.bin");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cut.bin"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("prepare-tracker"), std::string::npos);
  }
}

TEST(ViewpointModel, BuildTimePerView) {
  track::ViewpointModelOptions options;
  options.sphere_subdivisions = 2;  // 162 views; the time per view does not depend on the count
  const auto start = std::chrono::steady_clock::now();
  const auto model = track::build_viewpoint_model(test::spade_bit_mesh(), options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("[ metrics  ] 162 views x 200 points of a %zu-triangle mesh, 600 px: %.2f s (%.2f ms per view, %.1f s for 2,562)\n",
              test::spade_bit_mesh().faces.size(), seconds, 1000.0 * seconds / 162, seconds * 2562 / 162);
  EXPECT_EQ(model.views.size(), 162u);
  EXPECT_LT(seconds * 2562 / 162, 120.0);
}

TEST(ViewpointModel, RasterisingSilhouettesBeatsThePathTracersInstanceMask) {
  // One view: the built-in rasteriser (with contour tracing and point lifting) against the
  // renderer's instance mask at one sample per pixel, both 600 x 600, both single-threaded work
  // per view (the model builder runs views in parallel instead).
  const tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  track::ViewpointModelOptions options;
  options.sphere_subdivisions = 0;  // 12 views
  const auto t0 = std::chrono::steady_clock::now();
  track::build_viewpoint_model(test::spade_bit_mesh(), options);
  const double raster_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / 12.0;

  render::Scene scene;
  render::SceneObject tool;
  tool.mesh = std::make_shared<TriangleMesh>(test::spade_bit_mesh());
  // Side on, centred: the bit spans about 270 of the 600 pixels.
  tool.world_from_model.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  tool.world_from_model.translation() = Eigen::Vector3d(0.0, 47.5, 250.0);
  tool.instance_id = 1;
  scene.objects.push_back(tool);
  scene.environment.visible_to_camera = false;
  const render::PreparedScene prepared(scene);
  const render::RayTable rays(Camera::pinhole(600, 600, 700.0, 700.0, 299.5, 299.5));
  render::RenderOptions ro;
  ro.samples_per_pixel = 1;
  ro.max_bounces = 1;
  const auto t1 = std::chrono::steady_clock::now();
  const auto out = render::render_image(prepared, rays, 1, ro);
  const double render_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
  std::size_t hits = 0;
  for (auto id : out.instance_mask) hits += id == 1;
  std::printf("[ metrics  ] one 600x600 view: rasteriser + contour %.2f ms, path tracer instance mask %.2f ms (%zu px hit)\n",
              raster_ms, render_ms, hits);
  EXPECT_GT(hits, 1000u);
  EXPECT_LT(raster_ms, render_ms);
}

TEST(ViewpointModel, RejectsOptionsOutOfRange) {
  track::ViewpointModelOptions options;
  options.points_per_view = 2;
  EXPECT_THROW(track::build_viewpoint_model(test::spade_bit_mesh(), options), Error);
  options = {};
  options.sphere_radius_mm = 50.0;  // inside the bounding sphere
  EXPECT_THROW(track::build_viewpoint_model(test::spade_bit_mesh(), options), Error);
  EXPECT_THROW(track::build_viewpoint_model(TriangleMesh{}), Error);
}

}  // namespace
