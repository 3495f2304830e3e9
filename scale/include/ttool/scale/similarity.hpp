#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

// A similarity y = s R x + t between two point sets, fitted robustly.
namespace ttool::scale {

struct Similarity {
  double scale = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Eigen::Vector3d apply(const Eigen::Vector3d& x) const { return scale * (rotation * x) + translation; }
  Eigen::Matrix4d matrix() const;
  Similarity inverse() const;
};

// Least squares (Eigen::umeyama): columns of `from` map to the same columns of `to`. Needs at
// least 3 points that are not on one line (throws ttool::Error otherwise).
Similarity fit_similarity(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to);

// True when the points span a plane at least: the second singular value of the centred points is
// above `relative` times the first.
bool spans_a_plane(const Eigen::Matrix3Xd& points, double relative = 1e-3);

struct RobustSimilarityOptions {
  double inlier_threshold = 2.0;  // residual |to - s R from - t| in `to` units (mm for boards)
  int ransac_iterations = 300;
  std::uint64_t seed = 20240501;  // deterministic: the same input gives the same answer
  double trim_factor = 3.0;       // after RANSAC, drop residuals above trim_factor x inlier RMS
  int min_inliers = 3;
};

struct RobustSimilarity {
  Similarity transform;
  std::vector<bool> inliers;  // per column
  int inlier_count = 0;
  double rms = 0.0;           // residual RMS over the inliers, `to` units
};

// RANSAC over minimal 3-point samples, a least-squares refit on the consensus, then iterative
// trimming of residuals above trim_factor x RMS (and above the threshold) until stable.
RobustSimilarity fit_similarity_robust(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to,
                                       const RobustSimilarityOptions& options = {});

}  // namespace ttool::scale
