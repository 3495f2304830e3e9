#pragma once
// Private to mesh_compare: deterministic area-uniform points on a mesh surface.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "ttool/core/triangle_mesh.hpp"

namespace ttool::mesh::compare_detail {

// Uniform in [0, 1) from 53 bits of a 64-bit engine: the same on every standard library, unlike
// std::uniform_real_distribution.
class UnitRandom {
 public:
  explicit UnitRandom(std::uint64_t seed);
  double next();

 private:
  std::uint64_t state_;
};

// `count` points, each face chosen with probability proportional to its area.
std::vector<Eigen::Vector3d> sample_surface(const TriangleMesh& mesh, int count, std::uint64_t seed);

}  // namespace ttool::mesh::compare_detail
