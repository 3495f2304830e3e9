#include "ttool/scale/similarity.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <random>

#include "ttool/core/error.hpp"

namespace ttool::scale {

Eigen::Matrix4d Similarity::matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = scale * rotation;
  m.topRightCorner<3, 1>() = translation;
  return m;
}

Similarity Similarity::inverse() const {
  Similarity inv;
  inv.scale = 1.0 / scale;
  inv.rotation = rotation.transpose();
  inv.translation = -(inv.rotation * translation) / scale;
  return inv;
}

bool spans_a_plane(const Eigen::Matrix3Xd& points, double relative) {
  if (points.cols() < 3) return false;
  const Eigen::Matrix3Xd centred = points.colwise() - points.rowwise().mean();
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3Xd>(centred).singularValues();
  return sv[0] > 0.0 && sv[1] > relative * sv[0];
}

Similarity fit_similarity(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to) {
  if (from.cols() != to.cols() || from.cols() < 3 || !spans_a_plane(from) || !spans_a_plane(to)) {
    throw Error(fmt::format("a similarity needs at least 3 matching points that are not on one line, got {}; observe "
                            "more of the board.",
                            from.cols()));
  }
  const Eigen::Matrix4d T = Eigen::umeyama(from, to, true);
  Similarity s;
  s.scale = T.topLeftCorner<3, 3>().col(0).norm();
  s.rotation = T.topLeftCorner<3, 3>() / s.scale;
  s.translation = T.topRightCorner<3, 1>();
  return s;
}

namespace {

Eigen::VectorXd residuals(const Similarity& s, const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to) {
  Eigen::VectorXd r(from.cols());
  for (Eigen::Index i = 0; i < from.cols(); ++i) r[i] = (to.col(i) - s.apply(from.col(i))).norm();
  return r;
}

Eigen::Matrix3Xd columns(const Eigen::Matrix3Xd& m, const std::vector<bool>& keep) {
  Eigen::Matrix3Xd out(3, std::count(keep.begin(), keep.end(), true));
  Eigen::Index j = 0;
  for (Eigen::Index i = 0; i < m.cols(); ++i) {
    if (keep[static_cast<std::size_t>(i)]) out.col(j++) = m.col(i);
  }
  return out;
}

}  // namespace

RobustSimilarity fit_similarity_robust(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to,
                                       const RobustSimilarityOptions& options) {
  const Eigen::Index n = from.cols();
  if (n != to.cols() || n < 3) {
    throw Error(fmt::format("a robust similarity needs at least 3 matching points, got {}; observe more of the board.", n));
  }
  // RANSAC on minimal samples; raw generator output keeps the samples the same on every platform.
  std::mt19937_64 rng(options.seed);
  Similarity best;
  int best_count = -1;
  double best_cost = 0.0;
  const auto un = static_cast<std::uint64_t>(n);
  for (int it = 0; it < options.ransac_iterations; ++it) {
    Eigen::Index idx[3];
    idx[0] = static_cast<Eigen::Index>(rng() % un);
    do idx[1] = static_cast<Eigen::Index>(rng() % un); while (idx[1] == idx[0]);
    do idx[2] = static_cast<Eigen::Index>(rng() % un); while (idx[2] == idx[0] || idx[2] == idx[1]);
    Eigen::Matrix3Xd a(3, 3), b(3, 3);
    for (int k = 0; k < 3; ++k) {
      a.col(k) = from.col(idx[k]);
      b.col(k) = to.col(idx[k]);
    }
    if (!spans_a_plane(a, 1e-2) || !spans_a_plane(b, 1e-2)) continue;
    const Similarity s = fit_similarity(a, b);
    const Eigen::VectorXd r = residuals(s, from, to);
    int count = 0;
    double cost = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double e = std::min(r[i], options.inlier_threshold);
      cost += e * e;
      if (r[i] <= options.inlier_threshold) ++count;
    }
    if (count > best_count || (count == best_count && cost < best_cost)) {
      best = s;
      best_count = count;
      best_cost = cost;
    }
  }
  if (best_count < std::max(3, options.min_inliers)) {
    throw Error(fmt::format("no similarity maps {} of the {} triangulated corners onto the board within {} mm; check "
                            "that the board file matches the printed board.",
                            std::max(3, options.min_inliers), n, options.inlier_threshold));
  }
  RobustSimilarity out;
  out.transform = best;
  out.inliers.assign(static_cast<std::size_t>(n), false);
  const double extent = (to.colwise() - to.rowwise().mean()).colwise().norm().maxCoeff();
  for (int round = 0; round < 50; ++round) {
    const Eigen::VectorXd r = residuals(out.transform, from, to);
    double rms = 0.0;
    int count = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (r[i] <= options.inlier_threshold) {
        rms += r[i] * r[i];
        ++count;
      }
    }
    rms = count ? std::sqrt(rms / count) : 0.0;
    const double limit = std::min(options.inlier_threshold, std::max(options.trim_factor * rms, 1e-9 * extent));
    std::vector<bool> keep(static_cast<std::size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) keep[static_cast<std::size_t>(i)] = r[i] <= limit;
    const int kept = static_cast<int>(std::count(keep.begin(), keep.end(), true));
    if (kept < std::max(3, options.min_inliers)) break;
    const Eigen::Matrix3Xd a = columns(from, keep), b = columns(to, keep);
    if (!spans_a_plane(a) || !spans_a_plane(b)) break;
    const bool stable = keep == out.inliers;
    out.inliers = keep;
    out.transform = fit_similarity(a, b);
    if (stable) break;
  }
  const Eigen::VectorXd r = residuals(out.transform, from, to);
  out.inlier_count = 0;
  double sum = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (out.inliers[static_cast<std::size_t>(i)]) {
      ++out.inlier_count;
      sum += r[i] * r[i];
    }
  }
  if (out.inlier_count < std::max(3, options.min_inliers)) {
    throw Error(fmt::format("only {} of the {} triangulated corners fit the board within {} mm; check that the board "
                            "file matches the printed board.",
                            out.inlier_count, n, options.inlier_threshold));
  }
  out.rms = std::sqrt(sum / out.inlier_count);
  return out;
}

}  // namespace ttool::scale
