#pragma once
// A bit's axis as the line from the centre of its shank to its point (docs/wrap.md, "Bits").
//
// The principal axis of inertia alone is not enough for a scanned bit whose head is as wide as
// its visible length: a self-feeding bit of Ø50 standing 65 mm out of its stand has two nearly
// equal spreads, and a hull bulge of a few percent turns the principal axis by degrees. The
// shank's sections and the point are on the axis whatever the head's bulges.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ttool/core/triangle_mesh.hpp"

namespace ttool::mesh {

struct BitAxis {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();      // on the axis
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  // unit, towards the tip
  double shank_length_mm = 0.0;  // the round run above the lowest point the shank centre came from
  bool from_shank = false;       // false: no shank was found and this is the principal axis through the centroid
};

// From the principal axis `principal` (towards the tip) through `centroid`: the shank is the run
// of sections from the lowest point up whose radius about their own centre stays within 15 % of
// the first one's; its area-weighted centre and the centroid of the last 1 % below the tip set the
// axis, iterated from the new axis until it turns by less than 0.001 deg. With less than 5 mm of
// shank the principal axis is returned.
BitAxis bit_axis(const TriangleMesh& mesh, const Eigen::Vector3d& centroid, const Eigen::Vector3d& principal);

}  // namespace ttool::mesh
