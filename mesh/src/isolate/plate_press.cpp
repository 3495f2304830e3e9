#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <map>

#include "ttool/core/error.hpp"
#include "ttool/mesh/plate.hpp"

namespace ttool::mesh {

namespace {

struct Moments {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
};

Moments moments(const std::vector<Eigen::Vector3d>& points) {
  Moments m;
  for (const auto& p : points) m.mean += p / static_cast<double>(points.size());
  for (const auto& p : points) m.scatter += (p - m.mean) * (p - m.mean).transpose();
  return m;
}

Eigen::Vector3d least_spread(const Eigen::Matrix3d& scatter) {
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().col(0).normalized();
}

}  // namespace

PlateFit fit_plate_midplane(const OccupancyGrid& region) {
  std::vector<Eigen::Vector3d> cells;
  for (int k = 0; k < region.size.z(); ++k)
    for (int j = 0; j < region.size.y(); ++j)
      for (int i = 0; i < region.size.x(); ++i)
        if (region.occupied[region.index(i, j, k)]) cells.push_back(region.centre(i, j, k));
  if (cells.size() < 3) {
    throw Error(fmt::format("fit_plate_midplane: the carved region holds {} cells, too few for a plate; check the masks.",
                            cells.size()));
  }
  const Moments all = moments(cells);
  PlateFit fit;
  fit.normal = least_spread(all.scatter);
  fit.centre_mm = all.mean;
  // The lens is thick in the middle and thin at the rim, so its cells' mean is pulled toward
  // wherever more of it was left; the middles of its columns along the normal are not.
  const Eigen::Vector3d u = fit.normal.unitOrthogonal();
  const Eigen::Vector3d v = fit.normal.cross(u);
  std::map<std::pair<long, long>, std::pair<double, double>> columns;  // (u, v) bin -> (min, max) height
  double lowest = 0.0, highest = 0.0;
  for (const auto& c : cells) {
    const Eigen::Vector3d d = c - all.mean;
    const std::pair<long, long> bin{std::lround(d.dot(u) / region.cell_mm), std::lround(d.dot(v) / region.cell_mm)};
    const double h = d.dot(fit.normal);
    auto [it, fresh] = columns.emplace(bin, std::make_pair(h, h));
    if (!fresh) it->second = {std::min(it->second.first, h), std::max(it->second.second, h)};
    lowest = std::min(lowest, h);
    highest = std::max(highest, h);
  }
  fit.hull_thickness_mm = highest - lowest + region.cell_mm;
  std::vector<Eigen::Vector3d> middles;
  for (const auto& [bin, span] : columns) {
    middles.push_back(all.mean + region.cell_mm * (bin.first * u + bin.second * v) +
                      0.5 * (span.first + span.second) * fit.normal);
  }
  if (middles.size() >= 3) {
    const Moments mid = moments(middles);
    Eigen::Vector3d n = least_spread(mid.scatter);
    if (n.dot(fit.normal) < 0.0) n = -n;
    fit.normal = n;
    fit.centre_mm = mid.mean;
  }
  return fit;
}

PlateFit press_into_plate(IsolatedTool& tool, double thickness_mm) {
  if (!(std::isfinite(thickness_mm) && thickness_mm > 0.0)) {
    throw Error(fmt::format("the plate thickness {} mm is not a thickness; give the blade's thickness in mm as a "
                            "calliper measures it, e.g. --plate-thickness 1.4.",
                            thickness_mm));
  }
  PlateFit fit = fit_plate_midplane(tool.region);
  fit.thickness_mm = thickness_mm;
  const double half = 0.5 * thickness_mm;
  for (std::size_t i = 0; i < tool.points.size(); ++i) {
    const double h = (tool.points[i] - fit.centre_mm).dot(fit.normal);
    if (std::abs(h) <= half) continue;
    const double side = h > 0.0 ? 1.0 : -1.0;
    tool.points[i] -= (h - side * half) * fit.normal;
    if (i < tool.normals.size()) tool.normals[i] = side * fit.normal;
    ++fit.points_pressed;
  }
  return fit;
}

}  // namespace ttool::mesh
