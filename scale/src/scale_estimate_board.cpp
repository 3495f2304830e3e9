#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "ttool/core/error.hpp"
#include "ttool/scale/scale_estimate.hpp"

namespace ttool::scale {

namespace {

// Linear interpolation between order statistics (the "type 7" sample quantile).
double quantile(const std::vector<double>& sorted, double q) {
  const double h = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

[[noreturn]] void too_few(int reliable, int observed, const ScaleOptions& options) {
  throw Error(fmt::format(
      "only {} board corners were triangulated reliably ({} were seen at all; reliable means seen in at least {} photos "
      "with rays at least {} degrees apart and reprojection errors under {} px, and fitting the board) but {} are "
      "needed; take more photos that show the whole board from different angles, sharp and without glare on it.",
      reliable, observed, std::max(2, options.triangulation.min_views), options.triangulation.min_ray_angle_deg,
      options.triangulation.max_reprojection_px, options.min_corners));
}

}  // namespace

double two_sided_normal_quantile(double confidence) {
  if (!(confidence > 0.0 && confidence < 1.0)) {
    throw Error(fmt::format("the confidence level {} is not between 0 and 1; use e.g. 0.95.", confidence));
  }
  double lo = 0.0, hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::erf(mid / std::sqrt(2.0)) < confidence ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

namespace {

// `observed` counts the board corners seen in the photos, for messages; -1 when only the
// triangulated points are known.
ScaleEstimate fit_board(const Board& board, const std::vector<TriangulatedPoint>& points, const ScaleOptions& options,
                        int observed) {
  two_sided_normal_quantile(options.confidence);  // checks the level
  std::map<int, Eigen::Vector3d> layout;
  for (const BoardPoint& c : board.all_corners()) layout[c.id] = c.position_mm;
  std::vector<int> ids;
  std::vector<Eigen::Vector3d> sfm, mm;
  for (const TriangulatedPoint& p : points) {
    auto it = layout.find(p.id);
    if (it == layout.end()) continue;
    ids.push_back(p.id);
    sfm.push_back(p.position);
    mm.push_back(it->second);
  }
  ScaleEstimate est;
  est.confidence = options.confidence;
  est.corners_observed = observed >= 0 ? observed : static_cast<int>(ids.size());
  est.corners_triangulated = static_cast<int>(ids.size());
  const int needed = std::max(3, options.min_corners);
  if (est.corners_triangulated < needed) too_few(est.corners_triangulated, est.corners_observed, options);
  Eigen::Matrix3Xd from(3, static_cast<Eigen::Index>(ids.size())), to(3, static_cast<Eigen::Index>(ids.size()));
  for (std::size_t i = 0; i < ids.size(); ++i) {
    from.col(static_cast<Eigen::Index>(i)) = sfm[i];
    to.col(static_cast<Eigen::Index>(i)) = mm[i];
  }
  if (!spans_a_plane(from) || !spans_a_plane(to)) {
    throw Error(fmt::format("the {} triangulated board corners lie on one line, which fixes no scale; take more photos "
                            "that show the whole board from different angles.",
                            est.corners_triangulated));
  }
  const RobustSimilarity fit = fit_similarity_robust(from, to, options.similarity);
  est.sfm_to_board = fit.transform;
  est.mm_per_unit = fit.transform.scale;
  est.rms_mm = fit.rms;
  est.corners_used = fit.inlier_count;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (!fit.inliers[i]) {
      est.outlier_ids.push_back(ids[i]);
    } else {
      const auto k = static_cast<Eigen::Index>(i);
      est.residuals_mm.push_back((fit.transform.apply(from.col(k)) - to.col(k)).norm());
    }
  }
  if (est.corners_used < needed) too_few(est.corners_used, est.corners_observed, options);

  // Bootstrap over corners: each resample refits the similarity on the inliers drawn with
  // replacement; the percentiles of its scale bound the estimate.
  Eigen::Matrix3Xd in_from(3, est.corners_used), in_to(3, est.corners_used);
  for (std::size_t i = 0, j = 0; i < ids.size(); ++i) {
    if (!fit.inliers[i]) continue;
    in_from.col(static_cast<Eigen::Index>(j)) = from.col(static_cast<Eigen::Index>(i));
    in_to.col(static_cast<Eigen::Index>(j++)) = to.col(static_cast<Eigen::Index>(i));
  }
  std::mt19937_64 rng(options.bootstrap_seed);
  std::vector<double> scales;
  const auto m = static_cast<std::uint64_t>(est.corners_used);
  Eigen::Matrix3Xd a(3, est.corners_used), b(3, est.corners_used);
  for (int r = 0; r < options.bootstrap_resamples; ++r) {
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      const auto k = static_cast<Eigen::Index>(rng() % m);
      a.col(j) = in_from.col(k);
      b.col(j) = in_to.col(k);
    }
    if (!spans_a_plane(a) || !spans_a_plane(b)) continue;
    scales.push_back(fit_similarity(a, b).scale);
  }
  if (scales.size() < 20) too_few(est.corners_used, est.corners_observed, options);
  std::sort(scales.begin(), scales.end());
  const double tail = 0.5 * (1.0 - options.confidence);
  est.ci_low = std::min(quantile(scales, tail), est.mm_per_unit);
  est.ci_high = std::max(quantile(scales, 1.0 - tail), est.mm_per_unit);
  return est;
}

}  // namespace

ScaleEstimate estimate_scale_from_points(const Board& board, const std::vector<TriangulatedPoint>& points,
                                         const ScaleOptions& options) {
  return fit_board(board, points, options, -1);
}

ScaleEstimate estimate_scale_from_board(const Board& board, const std::vector<View>& views,
                                        const ScaleOptions& options) {
  std::map<int, bool> on_board;
  for (const BoardPoint& c : board.all_corners()) on_board[c.id] = true;
  std::vector<View> board_views = views;
  int observed = 0;
  std::map<int, bool> seen;
  for (View& v : board_views) {
    std::vector<CornerObservation> kept;
    for (const CornerObservation& o : v.observations) {
      if (!on_board.count(o.corner_id)) continue;
      kept.push_back(o);
      if (!seen[o.corner_id]) {
        seen[o.corner_id] = true;
        ++observed;
      }
    }
    v.observations = std::move(kept);
  }
  const Triangulation tri = triangulate(board_views, options.triangulation);
  ScaleEstimate est = fit_board(board, tri.points, options, observed);
  est.pixel_sigma = tri.pooled_sigma_px;
  return est;
}

}  // namespace ttool::scale
