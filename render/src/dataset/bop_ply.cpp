#include <fmt/format.h>

#include <Eigen/Geometry>

#include "bop_models.hpp"

namespace ttool::render::dataset {

std::string bop_ply_text(const TriangleMesh& mesh, const std::string& comment) {
  // Area-weighted: the cross product's length is twice the triangle's area.
  std::vector<Eigen::Vector3d> normals(mesh.vertices.size(), Eigen::Vector3d::Zero());
  for (const Eigen::Vector3i& f : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(f(0))];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(f(1))];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(f(2))];
    const Eigen::Vector3d n = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k) normals[static_cast<std::size_t>(f(k))] += n;
  }
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out),
                 "ply\nformat ascii 1.0\ncomment {}\nelement vertex {}\n"
                 "property float x\nproperty float y\nproperty float z\n"
                 "property float nx\nproperty float ny\nproperty float nz\n"
                 "element face {}\nproperty list uchar int vertex_indices\nend_header\n",
                 comment, mesh.vertices.size(), mesh.faces.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& v = mesh.vertices[i];
    const double length = normals[i].norm();
    const Eigen::Vector3d n = length > 0.0 ? Eigen::Vector3d(normals[i] / length) : Eigen::Vector3d::Zero();
    // + 0.0 turns -0 into 0, so the text does not depend on the sign of a zero.
    fmt::format_to(std::back_inserter(out), "{:.6f} {:.6f} {:.6f} {:.6f} {:.6f} {:.6f}\n", v.x() + 0.0, v.y() + 0.0,
                   v.z() + 0.0, n.x() + 0.0, n.y() + 0.0, n.z() + 0.0);
  }
  for (const Eigen::Vector3i& f : mesh.faces) fmt::format_to(std::back_inserter(out), "3 {} {} {}\n", f(0), f(1), f(2));
  return fmt::to_string(out);
}

}  // namespace ttool::render::dataset
