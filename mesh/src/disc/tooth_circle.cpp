// A band of the farthest points alone (an earlier rule) is one arc opposite the stand's cut, too
// short for a stable circle, so the fit uses every tooth tip round the rim instead.
#include "tooth_circle.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <utility>

#include "median.hpp"

namespace ttool::mesh {

namespace {

// Kasa's algebraic circle fit, |p|^2 = 2 c.p + k (linear in c and k): centre and radius.
std::optional<std::pair<Eigen::Vector2d, double>> circle_fit(const std::vector<Eigen::Vector2d>& points) {
  if (points.size() < 3) return std::nullopt;
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (const auto& p : points) {
    const Eigen::Vector3d row(2.0 * p.x(), 2.0 * p.y(), 1.0);
    normal += row * row.transpose();
    rhs += row * p.squaredNorm();
  }
  const Eigen::Vector3d solution = normal.ldlt().solve(rhs);
  const double r2 = solution(2) + solution.head<2>().squaredNorm();
  if (!solution.allFinite() || !(r2 > 0.0)) return std::nullopt;
  return std::make_pair(Eigen::Vector2d(solution.head<2>()), std::sqrt(r2));
}

}  // namespace

std::optional<ToothCircle> fit_tooth_circle(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& centroid,
                                            const Eigen::Vector3d& axis) {
  const Eigen::Vector3d n = axis.normalized();
  const Eigen::Vector3d u = n.unitOrthogonal();
  const Eigen::Vector3d w = n.cross(u);
  std::vector<Eigen::Vector2d> plane;
  plane.reserve(points.size());
  for (const auto& p : points) plane.emplace_back((p - centroid).dot(u), (p - centroid).dot(w));
  constexpr int kSectors = 360;
  constexpr int kTipWindow = 4;  // sectors either side; a tooth of a 24-tooth blade spans 15
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> kept;  // the last fit's tips; never empty once a fit was made
  for (int iteration = 0; iteration < 10; ++iteration) {
    std::vector<int> farthest(kSectors, -1);
    std::vector<double> radius(kSectors, 0.0);
    for (std::size_t i = 0; i < plane.size(); ++i) {
      const Eigen::Vector2d d = plane[i] - c;
      const double r = d.norm();
      int sector = static_cast<int>(std::floor((std::atan2(d.y(), d.x()) + M_PI) / (2.0 * M_PI) * kSectors));
      sector = std::clamp(sector, 0, kSectors - 1);
      if (r > radius[sector]) {
        radius[sector] = r;
        farthest[sector] = static_cast<int>(i);
      }
    }
    std::vector<double> seen;
    for (int k = 0; k < kSectors; ++k)
      if (farthest[k] >= 0) seen.push_back(radius[k]);
    if (seen.size() < 3) break;
    const double median = median_of(seen);
    // Teeth are a few per cent of the radius high; the stand's chord is far more inside.
    const double floor_radius = 0.94 * median;
    std::vector<Eigen::Vector2d> tips;
    for (int k = 0; k < kSectors; ++k) {
      if (farthest[k] < 0 || radius[k] < floor_radius) continue;
      // Only the tips: the farthest of the neighbouring sectors too, so the teeth's slopes, which
      // the cut chord leaves unevenly round the rim, do not pull the centre.
      bool tip = true;
      for (int d = -kTipWindow; d <= kTipWindow && tip; ++d)
        if (d != 0 && radius[(k + d + kSectors) % kSectors] > radius[k]) tip = false;
      if (tip) tips.push_back(plane[static_cast<std::size_t>(farthest[k])]);
    }
    auto fit = circle_fit(tips);
    if (!fit) break;
    std::vector<double> residual, spread;
    for (const auto& p : tips) residual.push_back((p - fit->first).norm() - fit->second);
    for (double r : residual) spread.push_back(std::abs(r));
    const double limit = std::max(3.0 * median_of(spread), 1e-3 * fit->second);
    kept.clear();
    for (std::size_t i = 0; i < tips.size(); ++i)
      if (std::abs(residual[i]) <= limit) kept.push_back(tips[i]);
    if (kept.size() < tips.size()) {
      if (auto refit = circle_fit(kept)) fit = refit;
    }
    const Eigen::Vector2d next = fit->first;
    const bool converged = (next - c).norm() < 1e-6 * median;
    c = next;
    if (converged) break;
  }
  if (kept.empty()) return std::nullopt;
  std::vector<double> tip_radii;
  for (const auto& p : kept) tip_radii.push_back((p - c).norm());
  ToothCircle circle;
  circle.centre = centroid + c.x() * u + c.y() * w;
  circle.radius = median_of(tip_radii);
  std::vector<double> deviation;
  for (double r : tip_radii) deviation.push_back(std::abs(r - circle.radius));
  circle.radius_spread = median_of(deviation);
  circle.outermost_tip = *std::max_element(tip_radii.begin(), tip_radii.end());
  circle.tips = kept.size();
  return circle;
}

}  // namespace ttool::mesh
