// The watertight wrap on point samples of analytic solids (known surface, volume and extent) and
// on broken soups; distances are exact signed distances to the true surface.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "test_wrap_shapes.hpp"
#include "ttool/core/error.hpp"
#include "ttool/mesh/mesh_compare.hpp"
#include "ttool/mesh/wrap.hpp"

namespace {

using namespace ttool::mesh;
using ttool::test::AnalyticShape;

constexpr double kSpacing = 0.25;  // the point spacing the issue asks about

struct SurfaceError {
  double mean = 0.0;
  double p99 = 0.0;
  double max = 0.0;
};

// |signed distance| at every vertex and every face centroid of the result.
SurfaceError surface_error(const ttool::TriangleMesh& mesh, const AnalyticShape& shape) {
  std::vector<double> d;
  for (const auto& v : mesh.vertices) d.push_back(std::abs(shape.signed_distance(v)));
  for (const auto& f : mesh.faces) {
    d.push_back(std::abs(shape.signed_distance((mesh.vertices[f[0]] + mesh.vertices[f[1]] + mesh.vertices[f[2]]) / 3.0)));
  }
  std::sort(d.begin(), d.end());
  SurfaceError e;
  for (double x : d) e.mean += x;
  e.mean /= static_cast<double>(d.size());
  e.p99 = d[d.size() * 99 / 100];
  e.max = d.back();
  return e;
}

void expect_watertight_and_close(const AnalyticShape& shape, const ttool::TriangleMesh& mesh, const WrapReport& report,
                                 double mean_tolerance, double p99_tolerance, double volume_tolerance) {
  EXPECT_TRUE(report.qa.qa.passes()) << (report.problems.empty() ? "" : report.problems.front());
  EXPECT_TRUE(report.qa.qa.closed);
  EXPECT_TRUE(report.qa.qa.manifold);
  EXPECT_FALSE(report.qa.qa.self_intersections);
  EXPECT_TRUE(report.qa.qa.outward);
  EXPECT_EQ(report.qa.connected_components, 1u);
  EXPECT_TRUE(report.offset_compensated);
  EXPECT_LE(report.triangles_final, 20000u);
  const SurfaceError e = surface_error(mesh, shape);
  EXPECT_LT(e.mean, mean_tolerance) << shape.name;
  EXPECT_LT(e.p99, p99_tolerance) << shape.name;
  EXPECT_NEAR(report.qa.qa.volume_mm3 / shape.volume, 1.0, volume_tolerance) << shape.name;
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(report.qa.qa.bbox_min[k], shape.bbox_min[k], 0.05) << shape.name << " axis " << k;
    EXPECT_NEAR(report.qa.qa.bbox_max[k], shape.bbox_max[k], 0.05) << shape.name << " axis " << k;
  }
  std::printf("[ figures  ] %s: %zu points, spacing %.3f mm, alpha %.3f mm, offset %.4f mm, %zu -> %zu triangles, "
              "error mean %.4f p99 %.4f max %.4f mm, volume %+.3f %%, %.2f s\n",
              shape.name.c_str(), shape.points.size(), report.input_spacing_mm, report.alpha_mm, report.offset_mm,
              report.triangles_wrapped, report.triangles_final, e.mean, e.p99, e.max,
              100.0 * (report.qa.qa.volume_mm3 / shape.volume - 1.0), report.seconds);
}

TEST(Wrap, SphereSamplesGiveAClosedSphereWithinAHundredthOfAMillimetre) {
  const auto shape = ttool::test::sphere_shape(6.0, kSpacing);
  WrapReport report;
  const auto mesh = wrap_watertight(shape.points, WrapOptions{}, &report);
  expect_watertight_and_close(shape, mesh, report, 0.01, 0.02, 0.003);
}

TEST(Wrap, DrillShankWithAFlatKeepsTheFlatAndTheRims) {
  const auto shape = ttool::test::flatted_cylinder_shape(4.0, 16.0, 1.0, kSpacing);
  WrapReport report;
  const auto mesh = wrap_watertight(shape.points, WrapOptions{}, &report);
  expect_watertight_and_close(shape, mesh, report, 0.02, 0.08, 0.005);
}

TEST(Wrap, TwoMillimetreDiscStaysOnePlateAndKeepsItsThickness) {
  const auto shape = ttool::test::disc_shape(15.0, 2.0, kSpacing);
  WrapReport report;
  const auto mesh = wrap_watertight(shape.points, WrapOptions{}, &report);
  expect_watertight_and_close(shape, mesh, report, 0.02, 0.08, 0.01);
}

TEST(Wrap, ThinPaddleKeepsItsCornersAndThickness) {
  const auto shape = ttool::test::paddle_shape({16.0, 24.0, 1.5}, kSpacing);
  WrapReport report;
  const auto mesh = wrap_watertight(shape.points, WrapOptions{}, &report);
  expect_watertight_and_close(shape, mesh, report, 0.02, 0.08, 0.01);
}

TEST(Wrap, CompensationRemovesAnExplicitOffset) {
  const auto shape = ttool::test::sphere_shape(6.0, kSpacing);
  WrapOptions options;
  options.offset_mm = 0.1;
  options.compensate_offset = false;
  WrapReport inflated_report;
  const auto inflated = wrap_watertight(shape.points, options, &inflated_report);
  options.compensate_offset = true;
  WrapReport report;
  const auto compensated = wrap_watertight(shape.points, options, &report);
  const double inflated_mean = surface_error(inflated, shape).mean;
  const double compensated_mean = surface_error(compensated, shape).mean;
  std::printf("[ figures  ] offset 0.1 mm: uncompensated error %.4f mm (report %.4f), compensated %.4f mm (report %.4f)\n",
              inflated_mean, inflated_report.mean_offset_after_mm, compensated_mean, report.mean_offset_after_mm);
  EXPECT_FALSE(inflated_report.offset_compensated);
  // Between samples the offset surface of the points sags towards them, so less than 0.1 on average.
  EXPECT_GT(inflated_mean, 0.05);
  EXPECT_TRUE(report.offset_compensated);
  EXPECT_LT(compensated_mean, 0.01);
  EXPECT_LT(report.mean_offset_after_mm, 0.01);
  EXPECT_TRUE(report.qa.qa.passes());
}

TEST(Wrap, DecimatesToTheTriangleBudget) {
  const auto shape = ttool::test::disc_shape(15.0, 2.0, kSpacing);
  WrapOptions options;
  options.max_triangles = 1500;
  WrapReport report;
  const auto mesh = wrap_watertight(shape.points, options, &report);
  std::printf("[ figures  ] budget 1500: %zu wrapped -> %zu final, error mean %.4f mm\n", report.triangles_wrapped,
              report.triangles_final, surface_error(mesh, shape).mean);
  EXPECT_LE(mesh.faces.size(), 1500u);
  EXPECT_GT(mesh.faces.size(), 1000u);
  EXPECT_TRUE(report.qa.qa.passes());
  EXPECT_LT(surface_error(mesh, shape).mean, 0.05);
}

// A soup with holes and duplicated, flipped faces: what a scanner or marching cubes can give.
TEST(Wrap, BrokenSoupBecomesAWatertightCopyOfTheSurface) {
  const auto shape = ttool::test::paddle_shape({16.0, 24.0, 1.5}, kSpacing);
  ttool::TriangleMesh clean = wrap_watertight(shape.points, WrapOptions{});
  ttool::TriangleMesh soup;
  soup.vertices = clean.vertices;
  for (std::size_t f = 0; f < clean.faces.size(); ++f) {
    if (f % 37 == 5) continue;                                               // holes
    if (f % 53 == 7) soup.faces.push_back({clean.faces[f][0], clean.faces[f][2], clean.faces[f][1]});  // flipped
    else soup.faces.push_back(clean.faces[f]);
    if (f % 41 == 3) soup.faces.push_back(clean.faces[f]);  // duplicated: a non-manifold edge
  }
  ASSERT_FALSE(compute_mesh_qa(soup).passes());
  // The holes are one face (about 0.4 mm) wide: the automatic alpha (2 median edges) bridges them.
  WrapReport report;
  const auto mesh = wrap_watertight(soup, WrapOptions{}, &report);
  EXPECT_TRUE(report.qa.qa.passes()) << (report.problems.empty() ? "" : report.problems.front());
  CompareOptions compare;
  compare.align = false;
  const auto c = compare_meshes(mesh, clean, compare);
  std::printf("[ figures  ] broken soup (%zu faces): alpha %.3f mm, chamfer to the clean mesh %.4f mm, Hausdorff %.4f mm, "
              "mean offset after %.4f mm\n",
              soup.faces.size(), report.alpha_mm, c.chamfer_mm, c.hausdorff_mm, report.mean_offset_after_mm);
  EXPECT_LT(c.chamfer_mm, 0.02);
  EXPECT_LT(c.hausdorff_mm, 0.3);
}

TEST(Wrap, RefusesUnusableInputWithOneSentence) {
  auto message = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const ttool::Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message([] { wrap_watertight(std::vector<Eigen::Vector3d>(3, Eigen::Vector3d::Zero()), WrapOptions{}); })
                .find("too few"),
            std::string::npos);
  auto points = ttool::test::sphere_shape(3.0, 0.5).points;
  points[10].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message([&] { wrap_watertight(points, WrapOptions{}); }).find("point 10"), std::string::npos);
  ttool::TriangleMesh bad;
  bad.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  bad.faces = {{0, 1, 5}};
  EXPECT_NE(message([&] { wrap_watertight(bad, WrapOptions{}); }).find("face 0"), std::string::npos);
  WrapOptions negative;
  negative.alpha_mm = -1.0;
  EXPECT_NE(message([&] { wrap_watertight(ttool::test::sphere_shape(3.0, 0.5).points, negative); }).find("alpha_mm"),
            std::string::npos);
}

TEST(Wrap, SameInputGivesTheSameMesh) {
  const auto shape = ttool::test::sphere_shape(4.0, 0.5);
  const auto a = wrap_watertight(shape.points, WrapOptions{});
  const auto b = wrap_watertight(shape.points, WrapOptions{});
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  ASSERT_EQ(a.faces.size(), b.faces.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i) ASSERT_EQ(a.vertices[i], b.vertices[i]);
  for (std::size_t i = 0; i < a.faces.size(); ++i) ASSERT_EQ(a.faces[i], b.faces[i]);
}

}  // namespace
