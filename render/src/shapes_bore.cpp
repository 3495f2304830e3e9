// A box with a round blind hole in its −y face: timber a bit has drilled into. Watertight: the
// four sides next to the bored face share every vertex of its outline, so no edge ends on another.
#include <algorithm>
#include <cmath>
#include <vector>

#include "ttool/core/error.hpp"
#include "ttool/render/shapes.hpp"

namespace ttool::render {
namespace {

constexpr double kTwoPi = 6.283185307179586;

// Where the ray from `centre` at `angle` leaves the rectangle |x| ≤ hx, |z| ≤ hz, snapped onto the
// side it leaves by, so that the point lies exactly on the neighbouring face's edge.
Eigen::Vector2d rectangle_exit(const Eigen::Vector2d& centre, double angle, double hx, double hz) {
  const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
  double t = 1e300;
  int side = 0;  // 0: ±x, 1: ±z
  if (std::abs(dir.x()) > 1e-12) t = ((dir.x() > 0 ? hx : -hx) - centre.x()) / dir.x();
  if (std::abs(dir.y()) > 1e-12) {
    const double tz = ((dir.y() > 0 ? hz : -hz) - centre.y()) / dir.y();
    if (tz < t) {
      t = tz;
      side = 1;
    }
  }
  Eigen::Vector2d p = centre + t * dir;
  if (side == 0) p.x() = dir.x() > 0 ? hx : -hx;
  else p.y() = dir.y() > 0 ? hz : -hz;
  // A corner's direction ends on both sides at once.
  for (const double c : {-hx, hx}) {
    if (std::abs(p.x() - c) < 1e-9 * (1.0 + hx)) p.x() = c;
  }
  for (const double c : {-hz, hz}) {
    if (std::abs(p.y() - c) < 1e-9 * (1.0 + hz)) p.y() = c;
  }
  return p;
}

// A planar convex polygon as a fan from its first point (reversed: from its last), turned to face
// `outward`.
void add_convex_polygon(TriangleMesh& mesh, std::vector<Eigen::Vector3d> points, const Eigen::Vector3d& outward) {
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < points.size(); ++i) normal += points[i].cross(points[(i + 1) % points.size()]);
  if (normal.dot(outward) < 0.0) std::reverse(points.begin(), points.end());
  const int first = static_cast<int>(mesh.vertices.size());
  for (const auto& p : points) mesh.vertices.push_back(p);
  for (int k = 1; k + 1 < static_cast<int>(points.size()); ++k) mesh.faces.emplace_back(first, first + k, first + k + 1);
}

}  // namespace

TriangleMesh make_box_with_bore(const Eigen::Vector3d& size, const Eigen::Vector2d& bore_xz, double radius, double depth,
                                int segments) {
  const double hx = 0.5 * size.x(), hy = 0.5 * size.y(), hz = 0.5 * size.z();
  if (!(size.minCoeff() > 0.0) || !(radius > 0.0) || !(depth > 0.0) || depth >= size.y() || segments < 8 ||
      std::abs(bore_xz.x()) + radius >= hx || std::abs(bore_xz.y()) + radius >= hz) {
    throw Error("make_box_with_bore needs a positive size, a bore inside the −y face and shallower than the box.");
  }
  // The rim and the face's outline at the same angles, the four corners among them.
  std::vector<double> angles;
  for (int k = 0; k < segments; ++k) angles.push_back(kTwoPi * k / segments);
  for (const double cx : {-hx, hx}) {
    for (const double cz : {-hz, hz}) {
      const double a = std::atan2(cz - bore_xz.y(), cx - bore_xz.x());
      angles.push_back(a < 0.0 ? a + kTwoPi : a);
    }
  }
  std::sort(angles.begin(), angles.end());
  const int n = static_cast<int>(angles.size());
  std::vector<Eigen::Vector3d> rim, outline;
  for (const double a : angles) {
    rim.emplace_back(bore_xz.x() + radius * std::cos(a), -hy, bore_xz.y() + radius * std::sin(a));
    const Eigen::Vector2d p = rectangle_exit(bore_xz, a, hx, hz);
    outline.emplace_back(p.x(), -hy, p.y());
  }

  TriangleMesh mesh;
  // The bored face: quads between rim and outline. Angles grow from +x towards +z, so
  // (rim_k, outline_k, outline_k+1) faces −y, out of the wood.
  const int rim0 = 0;
  for (const auto& p : rim) mesh.vertices.push_back(p);
  const int out0 = static_cast<int>(mesh.vertices.size());
  for (const auto& p : outline) mesh.vertices.push_back(p);
  for (int k = 0; k < n; ++k) {
    const int k1 = (k + 1) % n;
    mesh.faces.emplace_back(rim0 + k, out0 + k, out0 + k1);
    mesh.faces.emplace_back(rim0 + k, out0 + k1, rim0 + k1);
  }
  // The wall, facing the hole's axis, and the floor, facing −y (towards the opening).
  const int top0 = static_cast<int>(mesh.vertices.size());
  for (const auto& p : rim) mesh.vertices.push_back(p);
  const int bottom0 = static_cast<int>(mesh.vertices.size());
  for (const auto& p : rim) mesh.vertices.push_back(p + Eigen::Vector3d(0.0, depth, 0.0));
  for (int k = 0; k < n; ++k) {
    const int k1 = (k + 1) % n;
    mesh.faces.emplace_back(top0 + k, top0 + k1, bottom0 + k1);
    mesh.faces.emplace_back(top0 + k, bottom0 + k1, bottom0 + k);
  }
  const int floor_centre = static_cast<int>(mesh.vertices.size());
  mesh.vertices.emplace_back(bore_xz.x(), -hy + depth, bore_xz.y());
  for (int k = 0; k < n; ++k) mesh.faces.emplace_back(floor_centre, bottom0 + k, bottom0 + (k + 1) % n);

  // The four sides: their edge on the bored face carries every outline point on it.
  struct Side {
    int axis;     // 0: x, 2: z
    double sign;  // which side
  };
  for (const Side side : {Side{0, 1.0}, Side{0, -1.0}, Side{2, 1.0}, Side{2, -1.0}}) {
    const double at = side.sign * (side.axis == 0 ? hx : hz);
    const int along = side.axis == 0 ? 2 : 0;
    std::vector<Eigen::Vector3d> edge;
    for (const auto& p : outline) {
      if (p[side.axis] == at) edge.push_back(p);
    }
    std::sort(edge.begin(), edge.end(), [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a[along] < b[along]; });
    edge.erase(std::unique(edge.begin(), edge.end()), edge.end());
    Eigen::Vector3d far_end = edge.back(), far_start = edge.front();
    far_end.y() = hy;
    far_start.y() = hy;
    // Starting (either way round) at a far corner, so that no fan triangle has three points on
    // the subdivided edge.
    std::vector<Eigen::Vector3d> polygon = {far_start};
    polygon.insert(polygon.end(), edge.begin(), edge.end());
    polygon.push_back(far_end);
    Eigen::Vector3d outward = Eigen::Vector3d::Zero();
    outward[side.axis] = side.sign;
    add_convex_polygon(mesh, polygon, outward);
  }
  // The back face, +y.
  add_convex_polygon(mesh, {{-hx, hy, -hz}, {hx, hy, -hz}, {hx, hy, hz}, {-hx, hy, hz}}, Eigen::Vector3d::UnitY());
  return mesh;
}

}  // namespace ttool::render
