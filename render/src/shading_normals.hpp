#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "ttool/core/triangle_mesh.hpp"

namespace ttool::render {

// Unit face normals (counter-clockwise), zero for degenerate faces.
std::vector<Eigen::Vector3d> face_normals(const TriangleMesh& mesh);

// Three normals per face (corner order): at each corner the angle-weighted mean of the normals
// of the faces around that vertex that lie within `crease_angle_deg` of this face, so curved
// surfaces shade smoothly while edges sharper than the crease angle stay sharp.
std::vector<Eigen::Vector3d> smooth_corner_normals(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& faces,
                                                   double crease_angle_deg);

}  // namespace ttool::render
