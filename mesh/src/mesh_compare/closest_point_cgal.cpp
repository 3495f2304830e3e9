// The only CGAL translation unit of mesh_compare: an AABB tree over the mesh's triangles.
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <vector>

#include "closest_point.hpp"
#include "ttool/core/error.hpp"

namespace ttool::mesh::compare_detail {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangles = std::vector<Kernel::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Kernel::Point_3 to_point(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
}  // namespace

struct MeshClosestPoint::Impl {
  Triangles triangles;
  Tree tree;
};

MeshClosestPoint::MeshClosestPoint(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  impl_->triangles.reserve(mesh.faces.size());
  for (const auto& f : mesh.faces) {
    Kernel::Triangle_3 t(to_point(mesh.vertices[f[0]]), to_point(mesh.vertices[f[1]]), to_point(mesh.vertices[f[2]]));
    if (!t.is_degenerate()) impl_->triangles.push_back(t);
  }
  if (impl_->triangles.empty()) throw Error("mesh comparison: a mesh has no non-degenerate faces; compare closed models.");
  impl_->tree.insert(impl_->triangles.cbegin(), impl_->triangles.cend());
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
}

MeshClosestPoint::~MeshClosestPoint() = default;

ClosestPoint MeshClosestPoint::closest(const Eigen::Vector3d& query) const {
  const auto q = to_point(query);
  const auto [p, primitive] = impl_->tree.closest_point_and_primitive(q);
  const auto n = primitive->supporting_plane().orthogonal_vector();
  const Eigen::Vector3d point(p.x(), p.y(), p.z());
  return {point, Eigen::Vector3d(n.x(), n.y(), n.z()).normalized(), (point - query).norm()};
}

}  // namespace ttool::mesh::compare_detail
