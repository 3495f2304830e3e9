#include "mesh_clip.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace ttool::bench {

TriangleMesh clip_with_cap(const TriangleMesh& mesh, const Eigen::Vector3d& normal_in, double offset_mm) {
  const Eigen::Vector3d n = normal_in.normalized();
  TriangleMesh out;
  std::vector<Eigen::Vector3d> section;  // points where edges cross the plane
  auto add = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    const int base = static_cast<int>(out.vertices.size());
    out.vertices.push_back(a);
    out.vertices.push_back(b);
    out.vertices.push_back(c);
    out.faces.emplace_back(base, base + 1, base + 2);
  };
  for (const auto& f : mesh.faces) {
    std::vector<Eigen::Vector3d> polygon;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& p = mesh.vertices[static_cast<std::size_t>(f[k])];
      const Eigen::Vector3d& q = mesh.vertices[static_cast<std::size_t>(f[(k + 1) % 3])];
      const double dp = n.dot(p) - offset_mm, dq = n.dot(q) - offset_mm;
      if (dp >= 0.0) polygon.push_back(p);
      if ((dp >= 0.0) != (dq >= 0.0)) {
        const Eigen::Vector3d x = p + dp / (dp - dq) * (q - p);
        polygon.push_back(x);
        section.push_back(x);
      }
    }
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k) add(polygon[0], polygon[k], polygon[k + 1]);
  }
  if (section.size() < 3) return out;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& p : section) centre += p;
  centre /= static_cast<double>(section.size());
  const Eigen::Vector3d helper = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d u = n.cross(helper).normalized(), w = n.cross(u);
  std::sort(section.begin(), section.end(), [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::atan2((a - centre).dot(w), (a - centre).dot(u)) < std::atan2((b - centre).dot(w), (b - centre).dot(u));
  });
  // The cap faces -normal (out of the kept part): silhouettes do not care, but keep it consistent.
  for (std::size_t k = 0; k < section.size(); ++k) add(centre, section[(k + 1) % section.size()], section[k]);
  return out;
}

}  // namespace ttool::bench
