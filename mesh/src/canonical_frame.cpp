// The canonical frame of a closed tool model from its volume moments; conventions in
// docs/canonical-frame.md, method and accuracy in docs/wrap.md.
#include "ttool/mesh/canonical_frame.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "bit/bit_axis.hpp"
#include "disc/tooth_circle.hpp"
#include "disc/tooth_phase.hpp"
#include "perpendicular_plane.hpp"
#include "slab_section.hpp"
#include "ttool/core/error.hpp"
#include "ttool/mesh/parametric/typology_registry.hpp"

namespace ttool::mesh {

namespace {

// Volume, centroid and central second moment (∫ (x - g)(x - g)^T dV / V) of a closed mesh,
// summed over the signed tetrahedra from a reference point near the mesh (less cancellation).
struct VolumeMoments {
  double volume = 0.0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
};

VolumeMoments volume_moments(const TriangleMesh& mesh) {
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();
  for (const auto& v : mesh.vertices) reference += v;
  reference /= static_cast<double>(mesh.vertices.size());

  double volume = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d a = mesh.vertices[f[0]] - reference;
    const Eigen::Vector3d b = mesh.vertices[f[1]] - reference;
    const Eigen::Vector3d c = mesh.vertices[f[2]] - reference;
    const double det = a.dot(b.cross(c));
    const Eigen::Vector3d sum = a + b + c;
    volume += det / 6.0;
    first += det / 24.0 * sum;
    // ∫ x x^T over the tetrahedron (0, a, b, c) = det / 120 (a a^T + b b^T + c c^T + s s^T).
    second += det / 120.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + sum * sum.transpose());
  }
  VolumeMoments m;
  m.volume = volume;
  if (!(std::abs(volume) > 0.0)) return m;
  const Eigen::Vector3d g = first / volume;
  m.centroid = reference + g;
  m.spread = second / volume - g * g.transpose();
  return m;
}

Eigen::Isometry3d frame_from(const Eigen::Vector3d& x, const Eigen::Vector3d& z, const Eigen::Vector3d& origin) {
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R;
  R.row(0) = x.transpose();
  R.row(1) = y.transpose();
  R.row(2) = z.transpose();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = -R * origin;
  return T;
}

struct AxialRange {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
};

AxialRange axial_range(const TriangleMesh& mesh, const Eigen::Vector3d& centre, const Eigen::Vector3d& axis) {
  AxialRange r;
  for (const auto& v : mesh.vertices) {
    const double t = (v - centre).dot(axis);
    r.min = std::min(r.min, t);
    r.max = std::max(r.max, t);
  }
  return r;
}

double max_radius(const TriangleMesh& mesh, const Eigen::Vector3d& centre, const Eigen::Vector3d& axis) {
  double r = 0.0;
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d d = v - centre;
    r = std::max(r, (d - d.dot(axis) * axis).norm());
  }
  return r;
}

double major_angle(const Eigen::Matrix2d& spread) {
  return 0.5 * std::atan2(2.0 * spread(0, 1), spread(0, 0) - spread(1, 1));
}

// How elongated the slab's section is: 1 for a round one.
double anisotropy(const Eigen::Matrix2d& spread) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(spread);
  const double small = solver.eigenvalues()(0), large = solver.eigenvalues()(1);
  return small > 0.0 ? large / small : std::numeric_limits<double>::infinity();
}

// The width direction of the bit's point at its very tip: the lips of a twist drill, the paddle
// of a spade bit, the spurs of a brad point. The point's section turns along a fluted bit, so
// the directions of two slabs below the tip are extrapolated linearly to the tip; a flat bit
// gives the same direction in both.
Eigen::Vector3d tip_width_direction(const TriangleMesh& mesh, const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                                    double tip, double zone) {
  const auto [u, w] = perpendicular_plane(axis);
  const SlabSection lower = slab_section(mesh, centre, axis, u, w, tip - zone, tip - 0.5 * zone);
  const SlabSection upper = slab_section(mesh, centre, axis, u, w, tip - 0.5 * zone, tip);
  // A round or square point has no widest direction: x is then the first perpendicular of the
  // input frame (perpendicular_plane's u), not the rounding noise of an isotropic moment.
  constexpr double kIsotropic = 1.001;
  double angle = anisotropy(lower.spread + upper.spread) < kIsotropic ? 0.0 : major_angle(lower.spread + upper.spread);
  constexpr double kElongated = 1.5;
  if (anisotropy(lower.spread) > kElongated && anisotropy(upper.spread) > kElongated && upper.mean_t > lower.mean_t) {
    const double a_lower = major_angle(lower.spread), a_upper = major_angle(upper.spread);
    double turn = a_upper - a_lower;  // directions are modulo a half turn
    turn -= M_PI * std::round(turn / M_PI);
    angle = a_upper + turn * (tip - upper.mean_t) / (upper.mean_t - lower.mean_t);
  }
  return (std::cos(angle) * u + std::sin(angle) * w).normalized();
}

// The width direction at the tip from the whole fluted or flat head: going down from the tip in
// 2 mm slabs while the section stays elongated (a two-flute body, a paddle; a round shank ends
// it), the section's direction turns linearly with the height (a helix, or not at all), so a line
// through the unwrapped angles, extrapolated to the tip, is steadier than the two slabs of the
// point alone, which a carved point blunts. Empty with fewer than `kMinSlabs` such slabs.
std::optional<double> head_angle_at_tip(const TriangleMesh& mesh, const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                                        const Eigen::Vector3d& u, const Eigen::Vector3d& w, double tip, double bottom) {
  constexpr double kSlabMm = 2.0;
  constexpr double kElongated = 1.5;
  constexpr int kMinSlabs = 8;
  std::vector<double> ts, angles;
  for (double hi = tip; hi - kSlabMm >= bottom; hi -= kSlabMm) {
    const SlabSection slab = slab_section(mesh, centre, axis, u, w, hi - kSlabMm, hi);
    if (!(slab.area > 0.0) || anisotropy(slab.spread) <= kElongated) {
      if (static_cast<int>(ts.size()) >= kMinSlabs) break;  // the head has ended
      ts.clear();  // the point's last slabs may be too small to be elongated: start again below
      angles.clear();
      continue;
    }
    double a = major_angle(slab.spread);
    if (!angles.empty()) a = angles.back() + std::remainder(a - angles.back(), M_PI);  // modulo a half turn
    ts.push_back(slab.mean_t);
    angles.push_back(a);
  }
  const std::size_t n = ts.size();
  if (static_cast<int>(n) < kMinSlabs) return std::nullopt;
  double mt = 0.0, ma = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    mt += ts[i];
    ma += angles[i];
  }
  mt /= static_cast<double>(n);
  ma /= static_cast<double>(n);
  double stt = 0.0, sta = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    stt += (ts[i] - mt) * (ts[i] - mt);
    sta += (ts[i] - mt) * (angles[i] - ma);
  }
  const double turn_per_mm = stt > 0.0 ? sta / stt : 0.0;
  return ma + turn_per_mm * (tip - mt);
}

// Makes the sign of an in-plane direction deterministic when the tool is symmetric under a half
// turn: the component of largest magnitude is positive.
Eigen::Vector3d canonical_sign(const Eigen::Vector3d& d) {
  Eigen::Index largest = 0;
  d.cwiseAbs().maxCoeff(&largest);
  return d[largest] < 0.0 ? Eigen::Vector3d(-d) : d;
}

// Which way the teeth point about +axis: positive when counter-clockwise seen from +axis. The
// steep rake face of each tooth faces forward, its gentle back faces backward; the signed square
// of the tangential normal component weighs the steep faces more (the plain sum is zero).
double tooth_handedness(const TriangleMesh& mesh, const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                        double radius) {
  double s = 0.0;
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices[f[0]];
    const Eigen::Vector3d& b = mesh.vertices[f[1]];
    const Eigen::Vector3d& c = mesh.vertices[f[2]];
    const Eigen::Vector3d area_normal = 0.5 * (b - a).cross(c - a);
    const double area = area_normal.norm();
    if (!(area > 0.0)) continue;
    const Eigen::Vector3d n = area_normal / area;
    Eigen::Vector3d radial = (a + b + c) / 3.0 - centre;
    radial -= radial.dot(axis) * axis;
    if (radial.norm() < 0.8 * radius || std::abs(n.dot(axis)) > 0.5) continue;
    const double tangential = n.dot(axis.cross(radial.normalized()));
    s += area * tangential * std::abs(tangential);
  }
  return s;
}

// Teeth on -x: the toothed edge has more side area than the straight back.
double toothed_edge_sign(const TriangleMesh& mesh, const Eigen::Vector3d& x) {
  double plus = 0.0, minus = 0.0;
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d area_normal =
        0.5 * (mesh.vertices[f[1]] - mesh.vertices[f[0]]).cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]);
    const double area = area_normal.norm();
    if (!(area > 0.0)) continue;
    const double along = area_normal.dot(x) / area;
    if (along > 0.3) plus += area;
    if (along < -0.3) minus += area;
  }
  return minus - plus;
}

CanonicalFrame bit_frame(const TriangleMesh& mesh, const VolumeMoments& m, const Eigen::Matrix3d& axes,
                         const CanonicalFrameOptions& o) {
  // The principal axis nearest to `up`: the bit stands roughly upright, and a scanned bit's head
  // can spread wider than its visible length (a self-feeding bit deep in its stand).
  Eigen::Index along = 2;
  (axes.transpose() * o.up).cwiseAbs().maxCoeff(&along);
  Eigen::Vector3d principal = axes.col(along);
  if (principal.dot(o.up) < 0.0) principal = -principal;
  const BitAxis axis = bit_axis(mesh, m.centroid, principal);
  const Eigen::Vector3d& z = axis.direction;
  const AxialRange range = axial_range(mesh, axis.point, z);
  const double radius = max_radius(mesh, axis.point, z);
  // The head of a bit (flutes, a paddle) holds its orientation feature, turning with the helix up
  // to the point; a short, round-sectioned head leaves only the point itself; a pressed paddle's
  // normal fixes it best.
  Eigen::Vector3d width;
  const auto [u, w] = perpendicular_plane(z);
  const std::optional<double> head_angle = head_angle_at_tip(mesh, axis.point, z, u, w, range.max, range.min);
  if (head_angle) {
    width = (std::cos(*head_angle) * u + std::sin(*head_angle) * w).normalized();
  } else {
    width = tip_width_direction(mesh, axis.point, z, range.max, 0.6 * radius);
  }
  bool from_plate = false;
  if (o.flat_normal && o.flat_normal->allFinite()) {
    const Eigen::Vector3d across = z.cross(*o.flat_normal);
    constexpr double kMinSine = 0.5;  // the normal at least 30° off the axis
    if (across.norm() > kMinSine * o.flat_normal->norm()) {
      width = across.normalized();
      from_plate = true;
    }
  }
  const Eigen::Vector3d x = canonical_sign(width);
  const Eigen::Vector3d origin = axis.point + (range.min - o.hidden_length_mm) * z;
  CanonicalFrame frame;
  frame.canonical_from_input = frame_from(x, z, origin);
  frame.length_mm = range.max - range.min + o.hidden_length_mm;
  frame.diameter_mm = 2.0 * radius;
  frame.convention = fmt::format(
      "z is {} towards the tip, the origin is on it {:.3f} mm below the lowest visible point (the given hidden shank "
      "length), x follows {}, and the sign of x is arbitrary because bits are symmetric under a half turn.",
      axis.from_shank ? fmt::format("the line from the centre of the lowest {:.1f} mm of shank to the point", axis.shank_length_mm)
                      : std::string("the principal axis of inertia (no round shank was found)"),
      o.hidden_length_mm,
      from_plate   ? "the width of the pressed flat part (across its normal)"
      : head_angle ? "the widest direction of the head's sections, followed along their turn up to the tip"
                   : "the widest direction of the point");
  return frame;
}

CanonicalFrame disc_frame(const TriangleMesh& mesh, const VolumeMoments& m, const Eigen::Matrix3d& axes,
                          const CanonicalFrameOptions& o) {
  Eigen::Vector3d z = axes.col(0);  // smallest spread: across the plate
  const auto circle = fit_tooth_circle(mesh.vertices, m.centroid, z);
  const Eigen::Vector3d in_plane_centre = circle ? circle->centre : m.centroid;
  // The mid-plane passes through the centroid: the plate is symmetric about it, stand or not.
  const Eigen::Vector3d centre = in_plane_centre - (in_plane_centre - m.centroid).dot(z) * z;
  const double radius = max_radius(mesh, centre, z);
  const double handedness = tooth_handedness(mesh, centre, z, radius);
  if (handedness < 0.0) z = -z;
  Eigen::Vector3d up = o.up - o.up.dot(z) * z;
  if (up.norm() < 1e-6) up = perpendicular_plane(z).u;
  up.normalize();
  const std::optional<ToothPhase> phase = tooth_phase(mesh, centre, z, up, 0.0);
  const Eigen::Vector3d x =
      phase ? Eigen::Vector3d(std::cos(phase->angle_rad) * up + std::sin(phase->angle_rad) * z.cross(up)) : up;
  const AxialRange range = axial_range(mesh, centre, z);
  CanonicalFrame frame;
  frame.canonical_from_input = frame_from(x, z, centre);
  frame.length_mm = range.max - range.min;
  frame.diameter_mm = 2.0 * radius;
  frame.convention = fmt::format(
      "z is the arbor axis (least spread), signed so the teeth point counter-clockwise seen from +z{}, the origin is "
      "the centre of the circle through the tooth tips on the mid-plane, and x {}.",
      handedness == 0.0 ? " (no tooth asymmetry found, so that sign is arbitrary)" : "",
      phase ? fmt::format("points at the cutting corner of the tooth nearest the up direction ({} teeth found, {:.1f}° "
                          "from up; the teeth cannot be told apart)",
                          phase->teeth, phase->angle_rad * 180.0 / M_PI)
            : std::string("is the up direction in the blade plane (no periodic teeth found on the outline)"));
  return frame;
}

CanonicalFrame bar_frame(const TriangleMesh& mesh, const VolumeMoments& m, const Eigen::Matrix3d& axes,
                         const CanonicalFrameOptions& o) {
  Eigen::Vector3d z = axes.col(2);
  if (z.dot(o.up) < 0.0) z = -z;
  Eigen::Vector3d y = axes.col(0);  // across the thickness
  y -= y.dot(z) * z;
  y.normalize();
  Eigen::Vector3d x = y.cross(z);
  if (toothed_edge_sign(mesh, x) < 0.0) {
    x = -x;
    y = -y;
  }
  const AxialRange range = axial_range(mesh, m.centroid, z);
  // The centre line at the mount end: the middle of the width and thickness of the last 2 %.
  const double slice = std::max(2.0, 0.02 * (range.max - range.min));
  Eigen::Vector2d lo(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d d = v - m.centroid;
    if (d.dot(z) > range.min + slice) continue;
    const Eigen::Vector2d q(d.dot(x), d.dot(y));
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Eigen::Vector2d mid = 0.5 * (lo + hi);
  const Eigen::Vector3d origin = m.centroid + mid.x() * x + mid.y() * y + (range.min - o.hidden_length_mm) * z;
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo;
  for (const auto& v : mesh.vertices) {
    x_lo = std::min(x_lo, (v - origin).dot(x));
    x_hi = std::max(x_hi, (v - origin).dot(x));
  }
  CanonicalFrame frame;
  frame.canonical_from_input = frame_from(x, z, origin);
  frame.length_mm = range.max - range.min + o.hidden_length_mm;
  frame.diameter_mm = x_hi - x_lo;
  frame.convention = fmt::format(
      "z is the principal axis of inertia away from the mount, y is across the thickness, x is signed so the side "
      "with more edge area (the teeth) is on -x (arbitrary for a bar with cutters on both edges), and the origin is "
      "on the centre line {:.3f} mm below the lowest visible point (the given hidden length).",
      o.hidden_length_mm);
  return frame;
}

}  // namespace

ToolShape tool_shape_of_id(const std::string& tool_id) {
  const Typology* typology = typology_of_id(tool_id);
  if (typology == nullptr) {
    throw Error(fmt::format("tool id '{}' starts with no known typology; use one of: {}.", tool_id, typology_list()));
  }
  const std::string& name = typology->name;
  if (name == "circular_saw_blade") return ToolShape::disc;
  if (name == "saber_saw_blade" || name == "chain_saw_blade" || name == "chain_swordsaw_blade") return ToolShape::bar;
  return ToolShape::bit;
}

CanonicalFrame canonical_frame(const TriangleMesh& mesh, const CanonicalFrameOptions& options) {
  if (mesh.faces.empty() || mesh.vertices.empty()) {
    throw Error("canonical frame: the mesh has no faces; wrap the scan into a closed mesh first.");
  }
  if (!options.up.allFinite() || options.up.norm() < 1e-9) {
    throw Error("canonical frame: the up direction is zero; give the direction from the stand towards the tip.");
  }
  if (!std::isfinite(options.hidden_length_mm) || options.hidden_length_mm < 0.0) {
    throw Error(fmt::format("canonical frame: the hidden length is {} mm; give the shank length hidden in the stand "
                            "(0 or more).",
                            options.hidden_length_mm));
  }
  const VolumeMoments m = volume_moments(mesh);
  if (!(m.volume > 0.0)) {
    throw Error(fmt::format("canonical frame: the mesh encloses a volume of {:.3g} mm^3; it must be closed and "
                            "outward-oriented (run the wrap and its QA).",
                            m.volume));
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(m.spread);
  const Eigen::Matrix3d axes = solver.eigenvectors();  // columns by ascending spread
  CanonicalFrameOptions o = options;
  o.up.normalize();
  switch (options.shape) {
    case ToolShape::disc: return disc_frame(mesh, m, axes, o);
    case ToolShape::bar: return bar_frame(mesh, m, axes, o);
    case ToolShape::bit: break;
  }
  return bit_frame(mesh, m, axes, o);
}

TriangleMesh transformed_mesh(const TriangleMesh& mesh, const Eigen::Isometry3d& T) {
  TriangleMesh out = mesh;
  for (auto& v : out.vertices) v = T * v;
  const Eigen::Matrix3f R = T.linear().cast<float>();
  for (auto& b : out.brush) b = R * b;
  return out;
}

}  // namespace ttool::mesh
