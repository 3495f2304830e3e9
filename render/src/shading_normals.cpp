#include "shading_normals.hpp"

#include <algorithm>
#include <cmath>

namespace ttool::render {
namespace {

double corner_angle(const TriangleMesh& mesh, const Eigen::Vector3i& f, int corner) {
  const Eigen::Vector3d& p = mesh.vertices[f[corner]];
  const Eigen::Vector3d a = mesh.vertices[f[(corner + 1) % 3]] - p;
  const Eigen::Vector3d b = mesh.vertices[f[(corner + 2) % 3]] - p;
  const double na = a.norm();
  const double nb = b.norm();
  if (na <= 0.0 || nb <= 0.0) return 0.0;
  return std::acos(std::clamp(a.dot(b) / (na * nb), -1.0, 1.0));
}

}  // namespace

std::vector<Eigen::Vector3d> face_normals(const TriangleMesh& mesh) {
  std::vector<Eigen::Vector3d> normals(mesh.faces.size(), Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < mesh.faces.size(); ++i) {
    const Eigen::Vector3i& f = mesh.faces[i];
    const Eigen::Vector3d n =
        (mesh.vertices[f[1]] - mesh.vertices[f[0]]).cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]);
    const double length = n.norm();
    if (length > 0.0) normals[i] = n / length;
  }
  return normals;
}

std::vector<Eigen::Vector3d> smooth_corner_normals(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& faces,
                                                   double crease_angle_deg) {
  const double cos_crease = std::cos(crease_angle_deg * M_PI / 180.0);
  // Vertex → incident faces, in face order (deterministic).
  std::vector<std::vector<int>> incident(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.faces.size(); ++i) {
    for (int c = 0; c < 3; ++c) incident[mesh.faces[i][c]].push_back(static_cast<int>(i));
  }
  std::vector<Eigen::Vector3d> corners(mesh.faces.size() * 3, Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < mesh.faces.size(); ++i) {
    const Eigen::Vector3d& own = faces[i];
    for (int c = 0; c < 3; ++c) {
      const int vertex = mesh.faces[i][c];
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (const int g : incident[vertex]) {
        if (faces[g].dot(own) < cos_crease) continue;
        const Eigen::Vector3i& fg = mesh.faces[g];
        const int corner = fg[0] == vertex ? 0 : (fg[1] == vertex ? 1 : 2);
        sum += corner_angle(mesh, fg, corner) * faces[g];
      }
      const double length = sum.norm();
      corners[i * 3 + c] = length > 0.0 ? Eigen::Vector3d(sum / length) : own;
    }
  }
  return corners;
}

}  // namespace ttool::render
