#pragma once
// The part of a mesh's surface between two planes normal to an axis: its area, centroid and
// second moment in the plane. Faces are clipped to the slab exactly, so a few large faces (a
// plate-built spade paddle, a catalogue shank that is one prism) count as much of themselves as
// lies inside.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ttool/core/triangle_mesh.hpp"

namespace ttool::mesh {

struct SlabSection {
  double area = 0.0;
  double mean_t = 0.0;                                // area-weighted mean position along the axis
  Eigen::Vector2d mean_q = Eigen::Vector2d::Zero();   // area-weighted mean in the plane (u, w)
  Eigen::Matrix2d spread = Eigen::Matrix2d::Zero();   // ∫ q q^T dA about the centre, not normalised
};

// Positions are relative to `centre`: t along `axis`, q = (along u, along w); u, w, axis
// orthonormal. The slab is lo <= t <= hi.
SlabSection slab_section(const TriangleMesh& mesh, const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                         const Eigen::Vector3d& u, const Eigen::Vector3d& w, double lo, double hi);

}  // namespace ttool::mesh
