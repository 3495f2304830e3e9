// The benchmark's scores on cases with known answers: a model against itself moved, against a
// surface 0.2 mm outside it, a scan missing the part hidden in a stand, and scaled silhouettes.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "test_data.hpp"
#include "test_mesh_qa_shapes.hpp"
#include "ttool/core/camera.hpp"
#include "ttool/core/error.hpp"
#include "ttool/mesh/canonical_frame.hpp"
#include "ttool/mesh/mesh_compare.hpp"
#include "ttool/mesh/parametric/parametric_tool.hpp"
#include "ttool/mesh/parametric/toolset.hpp"

namespace {

using namespace ttool::mesh;

ttool::TriangleMesh twist_drill() {
  static const Toolset toolset = read_toolset(ttool::test::source_dir() / "recipes/toolsets/ttool-paper.yaml");
  GenerationOptions options;
  options.triangle_budget = 20000;
  return generate_parametric_tool(resolve_parametric_tool("twist_drill_bit_32_165", &toolset), options);
}

Eigen::Isometry3d translation(const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = t;
  return T;
}

TEST(MeshCompare, ModelAgainstItselfMovedIsRealignedToZero) {
  const auto truth = twist_drill();
  Eigen::Isometry3d motion = translation({0.3, -0.2, 0.4});
  motion.linear() = Eigen::AngleAxisd(0.5 * M_PI / 180.0, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  const auto c = compare_meshes(transformed_mesh(truth, motion), truth, CompareOptions{});
  const Eigen::Isometry3d residual = c.alignment * motion;
  const double rotation_deg = Eigen::AngleAxisd(residual.linear()).angle() * 180.0 / M_PI;
  std::printf("[ figures  ] self, moved 0.5 deg / 0.54 mm: chamfer %.5f mm, Hausdorff %.5f mm, residual %.5f deg "
              "%.5f mm after %d ICP iterations\n",
              c.chamfer_mm, c.hausdorff_mm, rotation_deg, residual.translation().norm(), c.icp_iterations_used);
  EXPECT_LT(c.chamfer_mm, 0.002);
  EXPECT_LT(c.hausdorff_mm, 0.02);
  EXPECT_LT(rotation_deg, 0.01);
  EXPECT_LT(residual.translation().norm(), 0.01);
}

// A cylinder r = 10, h = 50 against one of r = 10.2: 0.2 mm everywhere on the side, 0 on the caps.
TEST(MeshCompare, KnownOffsetSurfaceGivesTheAreaWeightedOffset) {
  const int n = 512;
  const double r = 10.0, h = 50.0, dr = 0.2;
  const auto truth = ttool::test::polygon_prism(n, r, h);
  const auto scanned = ttool::test::polygon_prism(n, r + dr, h);
  CompareOptions options;
  options.align = false;
  options.samples = 40000;
  const auto c = compare_meshes(scanned, truth, options);
  const double R = r + dr;
  // Scanned side at 0.2, the scanned caps' outer ring at 0.1 on average (to the truth's rim).
  const double expected_s2t = (2 * M_PI * R * h * dr + 2 * M_PI * (R * R - r * r) * dr / 2) / (2 * M_PI * R * h + 2 * M_PI * R * R);
  const double expected_t2s = (2 * M_PI * r * h * dr) / (2 * M_PI * r * h + 2 * M_PI * r * r);
  std::printf("[ figures  ] offset 0.2 mm: scanned->truth %.4f (expected %.4f), truth->scanned %.4f (expected %.4f), "
              "chamfer %.4f, Hausdorff %.4f, diameter error %.4f, length error %.4f mm\n",
              c.scanned_to_truth_mm, expected_s2t, c.truth_to_scanned_mm, expected_t2s, c.chamfer_mm, c.hausdorff_mm,
              c.diameter_error_mm, c.length_error_mm);
  EXPECT_NEAR(c.scanned_to_truth_mm, expected_s2t, 0.003);
  EXPECT_NEAR(c.truth_to_scanned_mm, expected_t2s, 0.003);
  EXPECT_NEAR(c.hausdorff_mm, dr, 0.002);
  EXPECT_NEAR(c.diameter_error_mm, 2 * dr, 1e-9);
  EXPECT_NEAR(c.length_error_mm, 0.0, 1e-9);
}

// The scan misses the 25 mm in the stand and has a flat cut there; the clip compares the rest.
TEST(MeshCompare, ClipIgnoresThePartHiddenInTheStand) {
  const auto truth = ttool::test::polygon_prism(128, 5.0, 100.0);
  const auto scanned = transformed_mesh(ttool::test::polygon_prism(128, 5.0, 75.0), translation({0, 0, 25}));
  CompareOptions options;
  options.clip = true;
  options.clip_offset_mm = 26.0;
  const auto clipped = compare_meshes(scanned, truth, options);
  options.clip = false;
  options.align = false;
  const auto whole = compare_meshes(scanned, truth, options);
  std::printf("[ figures  ] hidden 25 mm: clipped chamfer %.5f mm (ICP moved %.5f mm), unclipped chamfer %.3f mm\n",
              clipped.chamfer_mm, clipped.alignment.translation().norm(), whole.chamfer_mm);
  EXPECT_LT(clipped.chamfer_mm, 0.002);
  EXPECT_LT(clipped.alignment.translation().norm(), 0.01);
  EXPECT_NEAR(clipped.length_error_mm, 0.0, 1e-9);
  EXPECT_NEAR(clipped.diameter_error_mm, 0.0, 1e-9);
  EXPECT_GT(whole.chamfer_mm, 1.0);
}

ttool::Camera test_camera() { return ttool::Camera::pinhole(1280, 960, 1000.0, 1000.0, 639.5, 479.5); }

TEST(SilhouetteIoU, ModelAgainstItselfIsOne) {
  const auto model = twist_drill();
  const auto iou = silhouette_iou(model, model, test_camera(), 20, 3);
  EXPECT_EQ(iou.views, 20);
  EXPECT_EQ(iou.mean, 1.0);
  EXPECT_EQ(iou.min, 1.0);
}

// Scaled by 1 % about its centre, a convex model's silhouette nests inside the other with about
// 1.01^2 of its area: IoU = 1 / 1.0201 = 0.9803. Exact pixel-centre sampling must find that;
// a fill that grows every silhouette by half a pixel would report more.
TEST(SilhouetteIoU, OnePercentLargerCopyGivesTheAreaRatio) {
  const auto small = transformed_mesh(ttool::test::polygon_prism(96, 10.0, 40.0), translation({0, 0, -20}));
  auto large = small;
  for (auto& v : large.vertices) v *= 1.01;
  const auto iou = silhouette_iou(small, large, test_camera(), 100, 11);
  std::printf("[ figures  ] 1%% larger: IoU mean %.5f (area ratio %.5f), min %.5f over %d views\n", iou.mean,
              1.0 / (1.01 * 1.01), iou.min, iou.views);
  EXPECT_NEAR(iou.mean, 1.0 / (1.01 * 1.01), 0.002);
  EXPECT_GT(iou.min, 0.96);
  const auto again = silhouette_iou(small, large, test_camera(), 100, 11);
  EXPECT_EQ(again.mean, iou.mean);
}

TEST(MeshCompare, RefusesEmptyMeshesAndNoViews) {
  auto message = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const ttool::Error& e) {
      return e.what();
    }
    return "";
  };
  const auto cube = ttool::test::cube(10.0);
  EXPECT_NE(message([&] { compare_meshes(ttool::TriangleMesh{}, cube, CompareOptions{}); }).find("scanned"),
            std::string::npos);
  CompareOptions above;
  above.clip = true;
  above.clip_offset_mm = 50.0;
  EXPECT_NE(message([&] { compare_meshes(cube, cube, above); }).find("clip_offset_mm"), std::string::npos);
  EXPECT_NE(message([&] { silhouette_iou(cube, cube, test_camera(), 0, 1); }).find("views"), std::string::npos);
}

}  // namespace
