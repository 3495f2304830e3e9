#include "slab_section.hpp"

#include <algorithm>
#include <vector>

namespace ttool::mesh {

SlabSection slab_section(const TriangleMesh& mesh, const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                         const Eigen::Vector3d& u, const Eigen::Vector3d& w, double lo, double hi) {
  SlabSection m;
  std::vector<Eigen::Vector3d> polygon, clipped;
  auto clip = [&](double bound, double side) {  // keeps side * (t - bound) >= 0
    clipped.clear();
    for (std::size_t i = 0; i < polygon.size(); ++i) {
      const Eigen::Vector3d& p = polygon[i];
      const Eigen::Vector3d& q = polygon[(i + 1) % polygon.size()];
      const double dp = side * (p.dot(axis) - bound), dq = side * (q.dot(axis) - bound);
      if (dp >= 0.0) clipped.push_back(p);
      if ((dp >= 0.0) != (dq >= 0.0)) clipped.push_back(p + dp / (dp - dq) * (q - p));
    }
    polygon.swap(clipped);
  };
  for (const auto& f : mesh.faces) {
    polygon = {mesh.vertices[f[0]] - centre, mesh.vertices[f[1]] - centre, mesh.vertices[f[2]] - centre};
    const double ta = polygon[0].dot(axis), tb = polygon[1].dot(axis), tc = polygon[2].dot(axis);
    if (std::max({ta, tb, tc}) < lo || std::min({ta, tb, tc}) > hi) continue;
    clip(lo, 1.0);
    clip(hi, -1.0);
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
      const Eigen::Vector3d& a = polygon[0];
      const Eigen::Vector3d& b = polygon[k];
      const Eigen::Vector3d& c = polygon[k + 1];
      const double area = 0.5 * (b - a).cross(c - a).norm();
      const Eigen::Vector2d qa(a.dot(u), a.dot(w)), qb(b.dot(u), b.dot(w)), qc(c.dot(u), c.dot(w));
      const Eigen::Vector2d sum = qa + qb + qc;
      // ∫ q q^T dA over a triangle = A / 12 (sum of q_i q_i^T + (sum q_i)(sum q_i)^T).
      m.spread += area / 12.0 * (qa * qa.transpose() + qb * qb.transpose() + qc * qc.transpose() + sum * sum.transpose());
      m.area += area;
      m.mean_t += area * (a + b + c).dot(axis) / 3.0;
      m.mean_q += area / 3.0 * sum;
    }
  }
  if (m.area > 0.0) {
    m.mean_t /= m.area;
    m.mean_q /= m.area;
  }
  return m;
}

}  // namespace ttool::mesh
