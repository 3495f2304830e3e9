// Carving and isolation end to end on a rendered capture: a Ø10 × 150 rod standing in the
// capture recipe's 30 mm stand, 24 views on three rings through TTool's lens (radtan), the
// renderer's ground-truth silhouettes as masks (the tool only), and the same masks united with
// the projected stand block for isolation.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "board_texture_fixture.hpp"
#include "test_data.hpp"
#include "ttool/mesh/isolate.hpp"
#include "ttool/mesh/visual_hull.hpp"
#include "ttool/render/image_output.hpp"
#include "ttool/render/recipe.hpp"
#include "ttool/render/recipe_frame.hpp"
#include "ttool/render/shapes.hpp"

namespace tr = ttool::render;
namespace tmesh = ttool::mesh;

namespace {

constexpr double kRadius = 5.0;
constexpr double kLength = 150.0;
constexpr double kStandHeight = 30.0;
constexpr double kStandInsert = 25.0;
constexpr double kStandSide = 30.0;  // the recipe's block: max(30, radius + 16)

// TTool's orange camera; the output is the central 400 × 400 px enlarged twice, 0.37 mm a pixel
// at the rod, so that the measured errors are the carving's and not the pixels'.
const char* kRecipe =
    "kind: capture\nseed: 3\n"
    "camera:\n"
    "  inline: {model: radtan, width: 1280, height: 720, fx: 561.797, fy: 561.460, cx: 643.494, cy: 344.306,\n"
    "           distortion: [-0.247763, 0.0745897, 0.000200104, 0.000234762, -0.0105101]}\n"
    "render: {samples_per_pixel: 1, max_bounces: 1}\n"
    "output: {crop: [443, 144, 400, 400], size: [800, 800]}\n"
    "capture:\n  board: board.yaml\n  aim_jitter_mm: 0\n  distance_mm: [400, 440]\n"
    "  rings: [{elevation_deg: 25, views: 8}, {elevation_deg: 45, views: 8}, {elevation_deg: 65, views: 8}]\n";

struct Capture {
  Eigen::Vector2d centre{87.5, 125.0};  // the board's centre, where the recipe stands the tool
  std::vector<tmesh::HullView> tool_views;
  std::vector<tmesh::HullView> stand_views;  // tool ∪ projected stand block
  double render_seconds = 0.0;
};

// The stand block's silhouette: the convex hull of its densely sampled edges, projected.
cv::Mat stand_mask(const ttool::Camera& camera, const Eigen::Isometry3d& camera_from_world, const Eigen::Vector2d& centre) {
  std::vector<cv::Point> pixels;
  const double h = 0.5 * kStandSide;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d a(centre.x() + (corner & 1 ? h : -h), centre.y() + (corner & 2 ? h : -h), corner & 4 ? -kStandHeight : 0.0);
    for (int axis = 0; axis < 3; ++axis) {
      Eigen::Vector3d b = a;
      b[axis] = axis == 2 ? (a.z() == 0.0 ? -kStandHeight : 0.0) : 2.0 * centre[axis] - a[axis];
      for (int s = 0; s <= 60; ++s) {
        const auto pixel = camera.project(camera_from_world * (a + (b - a) * (s / 60.0)));
        if (pixel) pixels.emplace_back(static_cast<int>(std::lround(pixel->x())), static_cast<int>(std::lround(pixel->y())));
      }
    }
  }
  std::vector<cv::Point> hull;
  cv::convexHull(pixels, hull);
  cv::Mat mask = cv::Mat::zeros(camera.height(), camera.width(), CV_8U);
  cv::fillConvexPoly(mask, hull, cv::Scalar(255));
  return mask;
}

const Capture& capture() {
  static const Capture cap = [] {
    Capture c;
    const auto dir = ttool::test::scratch_dir("visual_hull_capture");
    const tr::Recipe recipe = tr::parse_recipe(kRecipe, dir / "capture.yaml");
    tr::RecipeInputs inputs;
    tr::RecipeTool rod;
    rod.id = "rod_bit_10_150";
    rod.typology = "twist_drill_bit";
    rod.obj_id = 1;
    ttool::TriangleMesh mesh = tr::make_cylinder(kRadius, kLength, 96);
    for (const auto& v : mesh.vertices) rod.bounds.extend(v);
    rod.mesh = std::make_shared<const ttool::TriangleMesh>(std::move(mesh));
    inputs.tools.push_back(rod);
    inputs.board = ttool::test::plain_board_texture(dir);
    const auto start = std::chrono::steady_clock::now();
    for (int index = 0; index < 24; ++index) {
      const tr::DatasetFrame frame = tr::render_recipe_frame(recipe, inputs, index);
      const auto& full = frame.render.full_masks.at(frame.instances.front().instance_id);
      cv::Mat mask(frame.render.height, frame.render.width, CV_8U);
      for (std::size_t i = 0; i < full.size(); ++i) mask.data[i] = full[i] ? 255 : 0;
      const Eigen::Isometry3d camera_from_world = frame.world_from_camera.inverse();
      c.tool_views.push_back({frame.camera, camera_from_world, mask, 1.0, cv::Mat()});
      c.stand_views.push_back({frame.camera, camera_from_world, mask | stand_mask(frame.camera, camera_from_world, c.centre), 1.0, cv::Mat()});
    }
    c.render_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return c;
  }();
  return cap;
}

tmesh::HullOptions options_around(const Eigen::Vector2d& centre) {
  tmesh::HullOptions o;
  o.bounds_mm = Eigen::AlignedBox3d(Eigen::Vector3d(centre.x() - 30, centre.y() - 30, -(kStandHeight - kStandInsert + kLength + 10.0)),
                                    Eigen::Vector3d(centre.x() + 30, centre.y() + 30, -0.5));
  o.voxel_mm = 0.25;
  return o;
}

double height(const Eigen::Vector3d& p) { return -p.z(); }

}  // namespace

TEST(VisualHullCapture, RenderedMasksCarveTheRodWithinATenthOfAMillimetre) {
  const Capture& cap = capture();
  const tmesh::CarvedHull hull = tmesh::carve_visual_hull(cap.tool_views, options_around(cap.centre));
  const double tip = kStandHeight - kStandInsert + kLength;  // 155 mm above the board
  std::vector<double> errors;
  double top = 0.0;
  for (const auto& p : hull.points) {
    top = std::max(top, height(p));
    // The side wall, away from both ends.
    if (height(p) < 15.0 || height(p) > tip - 10.0) continue;
    errors.push_back(std::hypot(p.x() - cap.centre.x(), p.y() - cap.centre.y()) - kRadius);
  }
  ASSERT_GT(errors.size(), 10000u);
  double mean = 0.0;
  double mean_abs = 0.0;
  for (const double e : errors) {
    mean += e / static_cast<double>(errors.size());
    mean_abs += std::abs(e) / static_cast<double>(errors.size());
  }
  std::sort(errors.begin(), errors.end(), [](double a, double b) { return std::abs(a) < std::abs(b); });
  const double p95 = std::abs(errors[errors.size() * 95 / 100]);
  std::printf("[ capture  ] rendered 24 views in %.1f s; carved %zu points in %.2f s (%zu dropped views); side wall: mean "
              "%.4f mm, mean |e| %.4f, p95 %.4f; top %.2f mm (tip %.0f)\n",
              cap.render_seconds, hull.points.size(), hull.stats.seconds, hull.stats.dropped_views.size(), mean, mean_abs, p95, top, tip);
  EXPECT_TRUE(hull.stats.dropped_views.empty());
  EXPECT_LT(mean_abs, 0.1);
  EXPECT_LT(p95, 0.2);
  // Cameras at 25°–65° look down on the flat tip, so the hull keeps a roof on it up to r·tan 25°.
  EXPECT_GT(top, tip - 0.2);
  EXPECT_LT(top, tip + kRadius * std::tan(25.0 * M_PI / 180.0) + 0.3);
  EXPECT_LT(hull.stats.seconds, 30.0);
}

TEST(VisualHullCapture, IsolationCutsTheStandOffTheRod) {
  const Capture& cap = capture();
  tmesh::HullOptions o = options_around(cap.centre);
  o.voxel_mm = 0.5;
  const tmesh::CarvedHull hull = tmesh::carve_visual_hull(cap.stand_views, o);
  const tmesh::IsolatedTool tool = tmesh::isolate_tool_head(hull, tmesh::IsolationOptions{});
  double widest = 0.0;
  double lowest = 1e300;
  for (const auto& p : tool.points) {
    lowest = std::min(lowest, height(p));
    if (height(p) > tool.stand_top_height_mm + 2.0) widest = std::max(widest, std::hypot(p.x() - cap.centre.x(), p.y() - cap.centre.y()));
  }
  std::printf("[ capture  ] stand face %.2f mm, cut %.2f mm, lowest kept %.2f mm; widest 2 mm above the cut %.3f mm (rod %.1f); "
              "%zu of %zu points kept\n",
              tool.stand_face_height_mm, tool.stand_top_height_mm, lowest, widest, kRadius, tool.points.size(), hull.points.size());
  ASSERT_TRUE(tool.stand_found);
  EXPECT_NEAR(tool.stand_face_height_mm, kStandHeight, 1.5);
  // The roof over the face reaches at most its diagonal · tan 25° above it.
  EXPECT_GT(tool.stand_top_height_mm, kStandHeight);
  EXPECT_LT(tool.stand_top_height_mm, kStandHeight + kStandSide * std::sqrt(2.0) * std::tan(25.0 * M_PI / 180.0) + 1.0);
  EXPECT_GE(lowest, tool.stand_top_height_mm);
  EXPECT_LT(widest, kRadius * 1.1);
}
