#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "ttool/core/error.hpp"
#include "ttool/scale/similarity.hpp"

namespace {

using namespace ttool::scale;

TEST(Similarity, RobustFitIgnoresOutliersAndInverts) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.05);
  Similarity truth;
  truth.scale = 41.7;
  truth.rotation = Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  truth.translation = Eigen::Vector3d(10, -20, 5);
  const int n = 60;
  Eigen::Matrix3Xd from(3, n), to(3, n);
  for (int i = 0; i < n; ++i) {
    from.col(i) = Eigen::Vector3d(i % 10, i / 10, 0.0) * 0.7;  // a plane, as a board is
    to.col(i) = truth.apply(from.col(i)) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  }
  for (int i : {4, 17, 33, 50, 51}) to.col(i) += Eigen::Vector3d(9, -4, 6);
  const RobustSimilarity fit = fit_similarity_robust(from, to);
  EXPECT_EQ(fit.inlier_count, n - 5);
  for (int i : {4, 17, 33, 50, 51}) EXPECT_FALSE(fit.inliers[static_cast<std::size_t>(i)]);
  EXPECT_NEAR(fit.transform.scale / truth.scale, 1.0, 1e-3);
  EXPECT_LT(fit.rms, 0.12);
  const Similarity back = fit.transform.inverse();
  EXPECT_LT((back.apply(fit.transform.apply(Eigen::Vector3d(1, 2, 3))) - Eigen::Vector3d(1, 2, 3)).norm(), 1e-9);
  EXPECT_LT((fit.transform.matrix() * back.matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-9);
}

TEST(Similarity, CollinearPointsAreRefused) {
  Eigen::Matrix3Xd line(3, 5);
  for (int i = 0; i < 5; ++i) line.col(i) = Eigen::Vector3d(i, 2 * i, 0);
  EXPECT_FALSE(spans_a_plane(line));
  EXPECT_THROW(fit_similarity(line, line), ttool::Error);
}

}  // namespace
