// Carving measured against the exact visual hull of convex silhouettes: a hexagonal prism (a bit
// stand-in, Ø16, 80 tall) seen by 24 pinhole cameras on three capture rings at 0.19 mm a pixel.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unordered_map>

#include <opencv2/imgproc.hpp>

#include "test_visual_hull_fixtures.hpp"
#include "ttool/core/error.hpp"
#include "ttool/mesh/visual_hull.hpp"

namespace tmesh = ttool::mesh;
namespace tt = ttool::test;

namespace {

struct PrismScene {
  tt::ConvexSolid solid = tt::vertical_prism(6, 8.0, -5.0, -85.0, Eigen::Vector2d::Zero());
  tt::RingCameras rings = tt::capture_rings(Eigen::Vector3d(0, 0, -45), 300.0, 800, 800, 1600.0, {25.0, 45.0, 65.0}, 8, 11);
  Eigen::AlignedBox3d bounds{Eigen::Vector3d(-30, -30, -100), Eigen::Vector3d(30, 30, -0.5)};
  std::vector<tmesh::HullView> views = tt::hull_views(solid, rings);
  tt::ExactConvexHull truth{solid, rings, bounds};

  tmesh::HullOptions options() const {
    tmesh::HullOptions o;
    o.bounds_mm = bounds;
    o.voxel_mm = 0.25;
    return o;
  }
};

const PrismScene& prism_scene() {
  static const PrismScene scene;
  return scene;
}

// The 0.25 mm carve of the exact masks, shared by the tests that only read it.
const tmesh::CarvedHull& prism_hull() {
  static const tmesh::CarvedHull hull = tmesh::carve_visual_hull(prism_scene().views, prism_scene().options());
  return hull;
}

// The scene's views with masks of their own (cv::Mat copies share pixels).
std::vector<tmesh::HullView> own_copy(const std::vector<tmesh::HullView>& views) {
  std::vector<tmesh::HullView> copy = views;
  for (auto& v : copy) v.mask = v.mask.clone();
  return copy;
}

double mean_signed(const std::vector<Eigen::Vector3d>& points, const tt::ExactConvexHull& truth) {
  double sum = 0.0;
  for (const auto& p : points) sum += truth.signed_distance(p);
  return points.empty() ? 0.0 : sum / static_cast<double>(points.size());
}

// Distance from `q` to the nearest point, with a hash grid of 1 mm cells (searches ±1 cell).
class NearestPoint {
 public:
  explicit NearestPoint(const std::vector<Eigen::Vector3d>& points) : points_(points) {
    for (std::size_t i = 0; i < points.size(); ++i) cells_[key(cell(points[i]))].push_back(i);
  }
  double distance(const Eigen::Vector3d& q) const {
    double best = 1e300;
    const Eigen::Vector3i c = cell(q);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = cells_.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == cells_.end()) continue;
          for (const std::size_t i : it->second) best = std::min(best, (points_[i] - q).norm());
        }
    return best;
  }

 private:
  static Eigen::Vector3i cell(const Eigen::Vector3d& p) {
    return Eigen::Vector3i(static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y())), static_cast<int>(std::floor(p.z())));
  }
  static long long key(const Eigen::Vector3i& c) { return ((c.x() + 4096LL) * 8192 + (c.y() + 4096LL)) * 8192 + (c.z() + 4096LL); }
  const std::vector<Eigen::Vector3d>& points_;
  std::unordered_map<long long, std::vector<std::size_t>> cells_;
};

void print_errors(const char* what, const tt::PointErrors& e, const tmesh::CarvedHull& hull) {
  std::printf("[ carve    ] %s: %zu points, mean |d| %.4f mm, p95 %.4f, max %.4f, deepest inside %.4f; %.2f s (screening %.2f, "
              "octree %.2f, surface %.2f), %zu field evaluations\n",
              what, hull.points.size(), e.mean_abs, e.p95_abs, e.max_abs, e.most_inside, hull.stats.seconds,
              hull.stats.screening_seconds, hull.stats.octree_seconds, hull.stats.surface_seconds, hull.stats.field_evaluations);
}

}  // namespace

TEST(VisualHull, SubVoxelPointsLieOnTheExactHullOfConvexMasks) {
  const PrismScene& scene = prism_scene();
  const tmesh::CarvedHull& hull = prism_hull();
  const tt::PointErrors e = tt::hull_errors(hull.points, scene.truth);
  print_errors("prism, exact masks", e, hull);
  // Pixels are 0.19 mm here; a binary mask puts its edge within ±half a pixel.
  const double bias = mean_signed(hull.points, scene.truth);
  std::printf("[ carve    ] mean signed distance %.4f mm (negative: inside)\n", bias);
  EXPECT_LT(std::abs(bias), 0.05);
  ASSERT_GT(hull.points.size(), 10000u);
  EXPECT_EQ(hull.stats.views_used, 24);
  EXPECT_TRUE(hull.stats.dropped_views.empty());
  EXPECT_LT(e.mean_abs, 0.05);
  EXPECT_LT(e.p95_abs, 0.09);
  EXPECT_LT(e.max_abs, 0.15);  // well within a voxel everywhere, corners included
  EXPECT_LT(hull.stats.seconds, 20.0);
}

TEST(VisualHull, PointsCoverTheHullAtVoxelSpacingWithOutwardNormals) {
  const PrismScene& scene = prism_scene();
  const tmesh::CarvedHull& hull = prism_hull();
  ASSERT_EQ(hull.points.size(), hull.normals.size());
  // Coverage: where rays from the axis leave the true hull, a point is within a voxel.
  const NearestPoint nearest(hull.points);
  double worst = 0.0;
  double sum = 0.0;
  int rays = 0;
  for (double z = -80.0; z <= -10.0; z += 1.7) {
    for (int a = 0; a < 90; ++a) {
      const double angle = 2.0 * M_PI * a / 90.0;
      const Eigen::Vector3d q = scene.truth.exit_point(Eigen::Vector3d(0, 0, z), Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0));
      const double d = nearest.distance(q);
      worst = std::max(worst, d);
      sum += d;
      ++rays;
    }
  }
  std::printf("[ carve    ] coverage: nearest point to the true hull, mean %.4f mm, max %.4f mm over %d rays\n", sum / rays, worst, rays);
  EXPECT_LT(worst, 0.25);
  EXPECT_LT(sum / rays, 0.12);
  // Normals: unit, and along the true face normal away from creases.
  int aligned = 0;
  std::vector<double> angles;
  for (std::size_t i = 0; i < hull.points.size(); ++i) {
    EXPECT_NEAR(hull.normals[i].norm(), 1.0, 1e-9);
    const double c = std::clamp(hull.normals[i].dot(scene.truth.normal_at(hull.points[i])), -1.0, 1.0);
    angles.push_back(std::acos(c) * 180.0 / M_PI);
    if (c > std::cos(10.0 * M_PI / 180.0)) ++aligned;
  }
  std::sort(angles.begin(), angles.end());
  std::printf("[ carve    ] normal error: median %.2f deg, p90 %.2f, p99 %.2f\n", angles[angles.size() / 2],
              angles[angles.size() * 9 / 10], angles[angles.size() * 99 / 100]);
  const double share = static_cast<double>(aligned) / static_cast<double>(hull.points.size());
  std::printf("[ carve    ] normals within 10 deg of the true face normal: %.1f %%\n", 100.0 * share);
  EXPECT_GT(share, 0.85);  // the rest lie on the creases between the views' facets
  EXPECT_LT(angles[angles.size() / 2], 3.0);
}

TEST(VisualHull, OccupancyAgreesWithTheExactHullAwayFromTheSurface) {
  const PrismScene& scene = prism_scene();
  const tmesh::CarvedHull& hull = prism_hull();
  const tmesh::OccupancyGrid& grid = hull.occupancy;
  EXPECT_NEAR(grid.cell_mm, 1.0, 1e-12);
  std::size_t wrong = 0;
  std::size_t judged = 0;
  for (int k = 0; k < grid.size.z(); ++k)
    for (int j = 0; j < grid.size.y(); ++j)
      for (int i = 0; i < grid.size.x(); ++i) {
        const Eigen::Vector3d c = grid.centre(i, j, k);
        if (!scene.bounds.contains(c)) continue;
        const double d = scene.truth.signed_distance(c);
        if (std::abs(d) < 0.15) continue;  // the cell centre lies on the surface, within the points' error
        ++judged;
        if (grid.at(i, j, k) != (d < 0.0)) ++wrong;
      }
  std::printf("[ carve    ] occupancy: %zu of %zu cells occupied, %zu disagree with the exact hull\n", grid.count(), judged, wrong);
  EXPECT_GT(grid.count(), 10000u);
  EXPECT_EQ(wrong, 0u);
}

TEST(VisualHull, ThreeWrongMasksOfTwentyFourDoNotEatTheModel) {
  const PrismScene& scene = prism_scene();
  std::vector<tmesh::HullView> views = own_copy(scene.views);
  std::mt19937 rng(3);
  const std::vector<int> wrong{4, 13, 21};
  for (const int v : wrong) tt::bite_mask(views[static_cast<std::size_t>(v)].mask, 3, 15.0, 30.0, rng);  // 3–6 mm bites

  const tmesh::CarvedHull naive = [&] {
    tmesh::HullOptions o = scene.options();
    o.voxel_mm = 1.0;
    o.max_disagreeing_views = 0;
    return tmesh::carve_visual_hull(views, o);
  }();
  const tt::PointErrors naive_errors = tt::hull_errors(naive.points, scene.truth);
  print_errors("3 bitten masks, no robustness", naive_errors, naive);
  EXPECT_LT(naive_errors.most_inside, -1.0) << "the bites must eat an unprotected hull, else this test proves nothing";

  const tmesh::CarvedHull hull = tmesh::carve_visual_hull(views, scene.options());
  const tt::PointErrors e = tt::hull_errors(hull.points, scene.truth);
  print_errors("3 bitten masks, automatic", e, hull);
  std::printf("[ carve    ] mask miss shares:");
  for (const double d : hull.stats.view_disagreement) std::printf(" %.4f", d);
  std::printf("\n");
  EXPECT_EQ(hull.stats.dropped_views, wrong);
  EXPECT_EQ(hull.stats.views_used, 21);
  EXPECT_GT(e.most_inside, -0.1);
  EXPECT_LT(e.mean_abs, 0.05);

  tmesh::HullOptions fixed = scene.options();
  fixed.voxel_mm = 1.0;
  fixed.max_disagreeing_views = 3;
  const tmesh::CarvedHull ranked = tmesh::carve_visual_hull(views, fixed);
  const tt::PointErrors r = tt::hull_errors(ranked.points, scene.truth);
  print_errors("3 bitten masks, 3 disagreeing views allowed", r, ranked);
  EXPECT_GT(r.most_inside, -0.1);
  EXPECT_LT(r.p95_abs, 3.0);
}

// A dark tool over black ink reads as ink: such a bite is marked doubtful by the silhouette stage,
// and then it carves only when more than max_doubtful_disagreeing_views views agree.
TEST(VisualHull, BitesMarkedDoubtfulNeedMoreViewsToCarve) {
  const PrismScene& scene = prism_scene();
  std::vector<tmesh::HullView> views = own_copy(scene.views);
  std::mt19937 rng(3);
  const std::vector<int> bitten{4, 13, 21};
  for (const int v : bitten) {
    tmesh::HullView& view = views[static_cast<std::size_t>(v)];
    const cv::Mat whole = view.mask.clone();
    tt::bite_mask(view.mask, 3, 15.0, 30.0, rng);  // 3–6 mm bites
    view.doubt = whole & ~view.mask;
  }
  const auto carve = [&](const std::vector<tmesh::HullView>& given, int doubtful) {
    tmesh::HullOptions o = scene.options();
    o.voxel_mm = 1.0;
    o.max_disagreeing_views = 0;
    o.max_doubtful_disagreeing_views = doubtful;
    return tmesh::carve_visual_hull(given, o);
  };
  const tmesh::CarvedHull ignoring = carve(views, -1);
  const tt::PointErrors ignored = tt::hull_errors(ignoring.points, scene.truth);
  print_errors("3 bites marked doubtful, doubt ignored", ignored, ignoring);
  EXPECT_LT(ignored.most_inside, -1.0) << "the bites must eat the hull when the doubt is ignored";

  const tmesh::CarvedHull heeding = carve(views, 3);
  const tt::PointErrors heeded = tt::hull_errors(heeding.points, scene.truth);
  print_errors("3 bites marked doubtful, up to 3 doubtful views", heeded, heeding);
  EXPECT_GT(heeded.most_inside, -0.1);
  EXPECT_LT(heeded.p95_abs, 0.6);

  // The same bites with the doubt elsewhere (a ring round the mask): they carve as before.
  std::vector<tmesh::HullView> misplaced = own_copy(views);
  for (const int v : bitten) {
    tmesh::HullView& view = misplaced[static_cast<std::size_t>(v)];
    cv::Mat grown;
    cv::dilate(view.mask, grown, cv::Mat::ones(9, 9, CV_8U));
    view.doubt = grown & ~view.mask;
    view.doubt.setTo(0, views[static_cast<std::size_t>(v)].doubt);
  }
  const tmesh::CarvedHull misled = carve(misplaced, 3);
  const tt::PointErrors elsewhere = tt::hull_errors(misled.points, scene.truth);
  print_errors("3 bites, doubt elsewhere", elsewhere, misled);
  EXPECT_LT(elsewhere.most_inside, -1.0);
}

TEST(VisualHull, SameInputGivesIdenticalPointsWhateverTheThreads) {
  const PrismScene& scene = prism_scene();
  tmesh::HullOptions o = scene.options();
  o.voxel_mm = 1.0;
  std::vector<tmesh::CarvedHull> hulls;
  for (const std::size_t threads : {1u, 2u}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    hulls.push_back(tmesh::carve_visual_hull(scene.views, o));
  }
  ASSERT_EQ(hulls[0].points.size(), hulls[1].points.size());
  EXPECT_EQ(hulls[0].points, hulls[1].points);
  EXPECT_EQ(hulls[0].normals, hulls[1].normals);
  EXPECT_EQ(hulls[0].occupancy.occupied, hulls[1].occupancy.occupied);
}

TEST(VisualHull, LowConfidenceViewsAreNotUsed) {
  const PrismScene& scene = prism_scene();
  std::vector<tmesh::HullView> views = own_copy(scene.views);
  views[2].confidence = 0.05;
  views[2].mask.setTo(0);  // would carve everything away
  tmesh::HullOptions o = scene.options();
  o.voxel_mm = 1.0;
  const tmesh::CarvedHull hull = tmesh::carve_visual_hull(views, o);
  EXPECT_EQ(hull.stats.dropped_views, std::vector<int>{2});
  EXPECT_GT(hull.points.size(), 1000u);
  EXPECT_GT(tt::hull_errors(hull.points, scene.truth).most_inside, -0.2);
}

TEST(VisualHull, RejectsInvalidInputsNamingTheOption) {
  const PrismScene& scene = prism_scene();
  const auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const ttool::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message([&] { tmesh::carve_visual_hull({}, scene.options()); }).find("no views"), std::string::npos);
  std::vector<tmesh::HullView> views = own_copy(scene.views);
  views[1].mask = cv::Mat::zeros(10, 10, CV_8U);
  EXPECT_NE(message([&] { tmesh::carve_visual_hull(views, scene.options()); }).find("mask of view 1"), std::string::npos);
  tmesh::HullOptions o = scene.options();
  o.bounds_mm.setEmpty();
  EXPECT_NE(message([&] { tmesh::carve_visual_hull(scene.views, o); }).find("bounds_mm"), std::string::npos);
  o = scene.options();
  o.voxel_mm = 0.0;
  EXPECT_NE(message([&] { tmesh::carve_visual_hull(scene.views, o); }).find("voxel_mm"), std::string::npos);
  o = scene.options();
  o.voxel_mm = 1e-4;
  EXPECT_NE(message([&] { tmesh::carve_visual_hull(scene.views, o); }).find("voxel_mm"), std::string::npos);
}
