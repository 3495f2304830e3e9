#include "ttool/render/shapes.hpp"

#include <cmath>

#include "ttool/core/error.hpp"

namespace ttool::render {
namespace {

constexpr double kTwoPi = 6.283185307179586;

void add_quad(TriangleMesh& mesh, int a, int b, int c, int d) {
  mesh.faces.emplace_back(a, b, c);
  mesh.faces.emplace_back(a, c, d);
}

}  // namespace

TriangleMesh make_quad(const Eigen::Vector3d& corner, const Eigen::Vector3d& edge_u, const Eigen::Vector3d& edge_v) {
  if (edge_u.cross(edge_v).norm() <= 0.0) {
    throw Error("make_quad needs two non-parallel, non-zero edges; check edge_u and edge_v.");
  }
  TriangleMesh mesh;
  mesh.vertices = {corner, corner + edge_u, corner + edge_u + edge_v, corner + edge_v};
  add_quad(mesh, 0, 1, 2, 3);
  return mesh;
}

TriangleMesh make_cylinder(double radius, double length, int segments) {
  if (!(radius > 0.0) || !(length > 0.0) || segments < 3) {
    throw Error("make_cylinder needs radius > 0, length > 0 and at least 3 segments.");
  }
  TriangleMesh mesh;
  // Side vertices are separate from the cap vertices so each cap has its own flat normal.
  for (int ring = 0; ring < 2; ++ring) {
    for (int i = 0; i < segments; ++i) {
      const double a = kTwoPi * i / segments;
      mesh.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), ring * length);
    }
  }
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    add_quad(mesh, i, j, segments + j, segments + i);
  }
  for (int cap = 0; cap < 2; ++cap) {
    const int centre = static_cast<int>(mesh.vertices.size());
    mesh.vertices.emplace_back(0.0, 0.0, cap * length);
    const int first = static_cast<int>(mesh.vertices.size());
    for (int i = 0; i < segments; ++i) {
      const double a = kTwoPi * i / segments;
      mesh.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), cap * length);
    }
    for (int i = 0; i < segments; ++i) {
      const int a = first + i;
      const int b = first + (i + 1) % segments;
      if (cap == 0) {
        mesh.faces.emplace_back(centre, b, a);
      } else {
        mesh.faces.emplace_back(centre, a, b);
      }
    }
  }
  mesh.brush.assign(mesh.vertices.size(), Eigen::Vector3f::UnitZ());
  return mesh;
}

TriangleMesh make_sphere(double radius, int segments, int rings) {
  if (!(radius > 0.0) || segments < 3 || rings < 2) {
    throw Error("make_sphere needs radius > 0, at least 3 segments and at least 2 rings.");
  }
  TriangleMesh mesh;
  mesh.vertices.emplace_back(0.0, 0.0, radius);
  for (int r = 1; r < rings; ++r) {
    const double theta = M_PI * r / rings;
    for (int i = 0; i < segments; ++i) {
      const double phi = kTwoPi * i / segments;
      mesh.vertices.emplace_back(radius * std::sin(theta) * std::cos(phi), radius * std::sin(theta) * std::sin(phi),
                                 radius * std::cos(theta));
    }
  }
  mesh.vertices.emplace_back(0.0, 0.0, -radius);
  const int south = static_cast<int>(mesh.vertices.size()) - 1;
  auto ring_vertex = [segments](int r, int i) { return 1 + (r - 1) * segments + (i % segments); };
  for (int i = 0; i < segments; ++i) mesh.faces.emplace_back(0, ring_vertex(1, i), ring_vertex(1, i + 1));
  for (int r = 1; r + 1 < rings; ++r) {
    for (int i = 0; i < segments; ++i) {
      add_quad(mesh, ring_vertex(r, i), ring_vertex(r + 1, i), ring_vertex(r + 1, i + 1), ring_vertex(r, i + 1));
    }
  }
  for (int i = 0; i < segments; ++i) {
    mesh.faces.emplace_back(south, ring_vertex(rings - 1, i + 1), ring_vertex(rings - 1, i));
  }
  return mesh;
}

TriangleMesh make_box(const Eigen::Vector3d& size) {
  if (!(size.minCoeff() > 0.0)) throw Error("make_box needs a positive size along every axis.");
  TriangleMesh mesh;
  const Eigen::Vector3d h = 0.5 * size;
  // Four vertices per face so that every face keeps its own normal under smooth shading.
  const Eigen::Vector3d axes[3] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      const Eigen::Vector3d n = sign * axes[axis];
      const Eigen::Vector3d u = axes[(axis + 1) % 3];
      const Eigen::Vector3d v = n.cross(u);
      const Eigen::Vector3d c = n.cwiseProduct(h);
      const double hu = u.cwiseAbs().dot(h);
      const double hv = v.cwiseAbs().dot(h);
      const int first = static_cast<int>(mesh.vertices.size());
      mesh.vertices.push_back(c - hu * u - hv * v);
      mesh.vertices.push_back(c + hu * u - hv * v);
      mesh.vertices.push_back(c + hu * u + hv * v);
      mesh.vertices.push_back(c - hu * u + hv * v);
      add_quad(mesh, first, first + 1, first + 2, first + 3);
    }
  }
  return mesh;
}

}  // namespace ttool::render
