#pragma once
// The circle through a saw blade's tooth tips, in its plane, from any points of its outline (a
// wrapped model's vertices, or the carved surface points before the wrap).
#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <vector>

namespace ttool::mesh {

struct ToothCircle {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // on the plane through `centroid` normal to `axis`
  double radius = 0.0;                               // median distance of the tips from the centre
  double radius_spread = 0.0;                        // median |distance - radius| of the tips
  double outermost_tip = 0.0;                        // the largest distance of a tip the fit kept
  std::size_t tips = 0;                              // tips the final fit used
};

// Around the current centre, the farthest point of each angular sector is the outline; sectors
// well inside the median radius (the chord the stand cut, a gullet's floor) are left out, the
// local maxima of the rest are the tips, and tips far off the circle through the others (where
// the chord meets the rim, or the stand's corners the roof trim leaves) are dropped before a
// second fit. Kasa's algebraic fit, iterated. nullopt when fewer than 3 tips are found.
std::optional<ToothCircle> fit_tooth_circle(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& centroid,
                                            const Eigen::Vector3d& axis);

}  // namespace ttool::mesh
