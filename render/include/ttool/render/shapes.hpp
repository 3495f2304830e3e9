#pragma once
// Simple meshes in millimetres for test scenes, ground planes and backgrounds. Faces are
// counter-clockwise seen from outside; brush directions are set where the shape has a natural
// grain (along the axis of a cylinder).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ttool/core/triangle_mesh.hpp"

namespace ttool::render {

// A rectangle corner + s·edge_u + t·edge_v (two triangles), facing edge_u × edge_v.
TriangleMesh make_quad(const Eigen::Vector3d& corner, const Eigen::Vector3d& edge_u, const Eigen::Vector3d& edge_v);

// A closed cylinder on the +z axis from z = 0 to z = length, with `segments` around;
// brush along +z.
TriangleMesh make_cylinder(double radius, double length, int segments);

// A UV sphere centred at the origin.
TriangleMesh make_sphere(double radius, int segments, int rings);

// An axis-aligned box centred at the origin.
TriangleMesh make_box(const Eigen::Vector3d& size);

// The same box with a round blind hole in its −y face, centred at (x, z) = `bore_xz`, of
// `radius` and `depth` (along +y, less than the box), `segments` around: timber a bit has
// drilled into. The face must hold the whole rim.
TriangleMesh make_box_with_bore(const Eigen::Vector3d& size, const Eigen::Vector2d& bore_xz, double radius, double depth,
                                int segments);

}  // namespace ttool::render
