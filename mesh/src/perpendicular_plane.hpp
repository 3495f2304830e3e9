#pragma once
// Two unit directions that, with a unit `axis`, make an orthonormal frame: the plane across it in
// which sections and columns are measured. Deterministic in the input frame (the helper is x,
// unless the axis is nearly x).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace ttool::mesh {

struct PerpendicularPlane {
  Eigen::Vector3d u, w;  // w = axis x u
};

inline PerpendicularPlane perpendicular_plane(const Eigen::Vector3d& axis) {
  const Eigen::Vector3d helper = std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d u = axis.cross(helper).normalized();
  return {u, axis.cross(u)};
}

}  // namespace ttool::mesh
