#include <algorithm>
#include <cmath>
#include <numeric>

#include "bop_models.hpp"

namespace ttool::render::dataset {

ModelInfo measure_model(const TriangleMesh& mesh) {
  ModelInfo info;
  if (mesh.vertices.empty()) return info;
  Eigen::Vector3d lo = mesh.vertices.front();
  Eigen::Vector3d hi = lo;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
    centre += v;
  }
  centre /= static_cast<double>(mesh.vertices.size());
  info.min = lo;
  info.size = hi - lo;

  // |a - b| <= |a - c| + |b - c|: sorted by distance from the centroid c, the inner loop stops as
  // soon as no later vertex can beat the best pair, which keeps elongated tools near linear.
  std::vector<std::size_t> order(mesh.vertices.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::vector<double> radius(mesh.vertices.size());
  for (std::size_t i = 0; i < radius.size(); ++i) radius[i] = (mesh.vertices[i] - centre).norm();
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return radius[a] > radius[b]; });
  double best_squared = 0.0;
  double best = 0.0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const double ri = radius[order[i]];
    if (2.0 * ri <= best) break;
    const Eigen::Vector3d& a = mesh.vertices[order[i]];
    for (std::size_t j = i + 1; j < order.size(); ++j) {
      if (ri + radius[order[j]] <= best) break;
      const double d2 = (a - mesh.vertices[order[j]]).squaredNorm();
      if (d2 > best_squared) {
        best_squared = d2;
        best = std::sqrt(d2);
      }
    }
  }
  info.diameter = best;
  return info;
}

}  // namespace ttool::render::dataset
