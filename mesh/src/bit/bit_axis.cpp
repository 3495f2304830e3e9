#include "bit_axis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "../perpendicular_plane.hpp"
#include "../slab_section.hpp"

namespace ttool::mesh {

namespace {

Eigen::Vector3d section_centre(const SlabSection& s, const Eigen::Vector3d& origin, const Eigen::Vector3d& axis,
                               const PerpendicularPlane& b) {
  return origin + s.mean_t * axis + s.mean_q.x() * b.u + s.mean_q.y() * b.w;
}

// The RMS distance of the section's surface from its own centre, in the plane.
double section_radius(const SlabSection& s) {
  if (!(s.area > 0.0)) return 0.0;
  return std::sqrt(std::max(0.0, s.spread.trace() / s.area - s.mean_q.squaredNorm()));
}

struct Step {
  Eigen::Vector3d point = Eigen::Vector3d::Zero(), direction = Eigen::Vector3d::Zero();
  double shank_length = 0.0;  // 0 when no shank or no point was found
};

// One refinement: the shank run and the point seen along `axis` through `origin`.
Step refine_once(const TriangleMesh& mesh, const Eigen::Vector3d& origin, const Eigen::Vector3d& axis) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& v : mesh.vertices) {
    const double t = (v - origin).dot(axis);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  const double length = hi - lo;
  const PerpendicularPlane b = perpendicular_plane(axis);
  // The flat cut at the stand's top is a section of its own, and seen along a tilted first axis it
  // reaches a little way up: start above it.
  const double start = lo + std::max(2.0, 0.03 * length), slab = std::max(1.0, 0.01 * length);
  double first_radius = 0.0, area = 0.0, end = start;
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  for (double t = start; t + slab <= lo + 0.5 * length; t += slab) {
    const SlabSection s = slab_section(mesh, origin, axis, b.u, b.w, t, t + slab);
    const double r = section_radius(s);
    if (!(r > 0.0)) break;
    if (first_radius == 0.0) first_radius = r;
    if (r > 1.15 * first_radius) break;
    weighted += s.area * section_centre(s, origin, axis, b);
    area += s.area;
    end = t + slab;
  }
  Step step;
  if (!(area > 0.0)) return step;
  const Eigen::Vector3d shank_centre = weighted / area;
  const double point_zone = std::max(0.5, 0.01 * length);
  const SlabSection tip = slab_section(mesh, origin, axis, b.u, b.w, hi - point_zone, hi);
  if (!(tip.area > 0.0)) return step;
  step.point = shank_centre;
  step.direction = (section_centre(tip, origin, axis, b) - shank_centre).normalized();
  step.shank_length = end - start;
  return step;
}

}  // namespace

BitAxis bit_axis(const TriangleMesh& mesh, const Eigen::Vector3d& centroid, const Eigen::Vector3d& principal) {
  BitAxis axis;
  axis.point = centroid;
  axis.direction = principal.normalized();
  constexpr double kMinShankMm = 5.0;
  constexpr int kMaxSteps = 8;
  const double converged = std::cos(0.001 * M_PI / 180.0);
  Eigen::Vector3d origin = centroid, direction = axis.direction;
  for (int i = 0; i < kMaxSteps; ++i) {
    const Step step = refine_once(mesh, origin, direction);
    if (step.shank_length < kMinShankMm || !step.direction.allFinite()) break;
    const bool done = step.direction.dot(direction) > converged;
    origin = step.point;
    direction = step.direction;
    axis = {origin, direction, step.shank_length, true};
    if (done) break;
  }
  return axis;
}

}  // namespace ttool::mesh
