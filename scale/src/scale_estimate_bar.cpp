#include <fmt/format.h>

#include <cmath>
#include <map>

#include "ttool/core/error.hpp"
#include "ttool/scale/scale_estimate.hpp"

namespace ttool::scale {

namespace {

constexpr int kMinDofForNoise = 20;

}  // namespace

ScaleBarEstimate estimate_scale_from_bars(const std::vector<View>& views, const std::vector<ScaleBar>& bars,
                                          const ScaleOptions& options) {
  const double z = two_sided_normal_quantile(options.confidence);
  if (bars.empty()) throw Error("no scale bar was given; give at least one pair of marker ids and their distance in mm.");
  for (const ScaleBar& bar : bars) {
    if (!(bar.distance_mm > 0.0) || !std::isfinite(bar.distance_mm) || bar.marker_a == bar.marker_b) {
      throw Error(fmt::format("scale bar {}-{} needs two different markers and a positive distance in mm (got {} mm).",
                              bar.marker_a, bar.marker_b, bar.distance_mm));
    }
  }
  // Marker corners and centres are triangulated together; the corners give the pixel noise.
  std::vector<View> with_centres = views;
  for (View& v : with_centres) {
    const auto centres = marker_centre_observations(v);
    v.observations.insert(v.observations.end(), centres.begin(), centres.end());
  }
  const Triangulation tri = triangulate(with_centres, options.triangulation);
  std::map<int, const TriangulatedPoint*> by_id;
  double sum_sq = 0.0;
  int dof = 0;
  for (const TriangulatedPoint& p : tri.points) {
    by_id[p.id] = &p;
    if (is_marker_corner_id(p.id)) {
      sum_sq += p.sum_squared_px;
      dof += 2 * p.views_used - 3;
    }
  }
  ScaleBarEstimate est;
  est.confidence = options.confidence;
  est.pixel_sigma = dof >= kMinDofForNoise ? std::sqrt(sum_sq / dof) : options.prior_sigma_px;
  // The diagonals' intersection averages its four corners: about sigma / sqrt(2) per axis.
  const double centre_sigma = est.pixel_sigma / std::sqrt(2.0);
  double weight_sum = 0.0, weighted = 0.0;
  for (const ScaleBar& bar : bars) {
    const TriangulatedPoint* ends[2] = {nullptr, nullptr};
    const int markers[2] = {bar.marker_a, bar.marker_b};
    for (int e = 0; e < 2; ++e) {
      auto it = by_id.find(marker_centre_id(markers[e]));
      if (it == by_id.end()) {
        throw Error(fmt::format("scale bar {}-{}: marker {} was not triangulated (it needs all 4 corners sharp in at least "
                                "{} photos, from different angles); take more photos that show it.",
                                bar.marker_a, bar.marker_b, markers[e], std::max(2, options.triangulation.min_views)));
      }
      ends[e] = it->second;
    }
    ScaleBarResult result;
    result.bar = bar;
    const Eigen::Vector3d d = ends[0]->position - ends[1]->position;
    result.distance_units = d.norm();
    const Eigen::Vector3d u = d / result.distance_units;
    const Eigen::Matrix3d cov = centre_sigma * centre_sigma * (ends[0]->covariance_per_px2 + ends[1]->covariance_per_px2);
    result.sigma_units = std::sqrt(u.dot(cov * u));
    result.mm_per_unit = bar.distance_mm / result.distance_units;
    const double sigma_scale = result.mm_per_unit * result.sigma_units / result.distance_units;
    const double w = 1.0 / (sigma_scale * sigma_scale);
    weight_sum += w;
    weighted += w * result.mm_per_unit;
    est.bars.push_back(result);
  }
  est.mm_per_unit = weighted / weight_sum;
  est.sigma = 1.0 / std::sqrt(weight_sum);
  if (est.bars.size() >= 2) {
    // Bars that disagree more than their covariances allow widen the interval (Birge ratio).
    double chi2 = 0.0;
    for (const ScaleBarResult& r : est.bars) {
      const double sigma_i = r.mm_per_unit * r.sigma_units / r.distance_units;
      chi2 += std::pow((r.mm_per_unit - est.mm_per_unit) / sigma_i, 2);
    }
    est.sigma *= std::max(1.0, std::sqrt(chi2 / static_cast<double>(est.bars.size() - 1)));
  }
  for (ScaleBarResult& r : est.bars) r.residual_mm = r.distance_units * est.mm_per_unit - r.bar.distance_mm;
  est.ci_low = est.mm_per_unit - z * est.sigma;
  est.ci_high = est.mm_per_unit + z * est.sigma;
  return est;
}

}  // namespace ttool::scale
