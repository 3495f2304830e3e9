#pragma once
// Private to mesh_compare: closest points on a triangle mesh, with CGAL behind a small interface
// so that only closest_point_cgal.cpp pays CGAL's compile time.
#include <Eigen/Core>
#include <memory>

#include "ttool/core/triangle_mesh.hpp"

namespace ttool::mesh::compare_detail {

struct ClosestPoint {
  Eigen::Vector3d point;
  Eigen::Vector3d normal;  // unit normal of the closest face
  double distance;
};

class MeshClosestPoint {
 public:
  explicit MeshClosestPoint(const TriangleMesh& mesh);
  ~MeshClosestPoint();
  MeshClosestPoint(const MeshClosestPoint&) = delete;
  MeshClosestPoint& operator=(const MeshClosestPoint&) = delete;

  ClosestPoint closest(const Eigen::Vector3d& query) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ttool::mesh::compare_detail
