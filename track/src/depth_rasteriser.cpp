#include "depth_rasteriser.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

namespace ttool::track {

FaceCulling culling_for(const TriangleMesh& mesh) {
  // Directed edge a→b, counted; closed and consistently oriented means each appears once and its
  // reverse once too.
  std::unordered_map<std::uint64_t, int> directed;
  directed.reserve(mesh.faces.size() * 3);
  auto key = [](int a, int b) { return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b); };
  for (const auto& f : mesh.faces) {
    for (int k = 0; k < 3; ++k) ++directed[key(f[k], f[(k + 1) % 3])];
  }
  for (const auto& [edge, count] : directed) {
    const auto reverse = directed.find((edge << 32) | (edge >> 32));
    if (count != 1 || reverse == directed.end() || reverse->second != 1) return FaceCulling::none;
  }
  double six_volume = 0.0;
  for (const auto& f : mesh.faces) {
    six_volume += mesh.vertices[static_cast<std::size_t>(f[0])].dot(
        mesh.vertices[static_cast<std::size_t>(f[1])].cross(mesh.vertices[static_cast<std::size_t>(f[2])]));
  }
  if (six_volume > 0.0) return FaceCulling::keep_front;
  if (six_volume < 0.0) return FaceCulling::keep_back;
  return FaceCulling::none;
}

namespace {

// Rows wider than this many pixels are clipped to the face before testing pixels; narrower ones
// are cheaper to test whole.
constexpr int kWideRow = 8;

// Narrows [lo, hi] to where w0 + slope·x >= 0.
void clip_span(double w0, double slope, double& lo, double& hi) {
  if (slope > 0.0) lo = std::max(lo, -w0 / slope);
  else if (slope < 0.0) hi = std::min(hi, -w0 / slope);
  else if (w0 < 0.0) hi = lo - 3.0;  // never inside: an empty span even after widening
}

}  // namespace

FacePlanes face_planes(const TriangleMesh& mesh) {
  FacePlanes planes;
  planes.normals.reserve(mesh.faces.size());
  planes.offsets.reserve(mesh.faces.size());
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(f[0])];
    const Eigen::Vector3d n = (mesh.vertices[static_cast<std::size_t>(f[1])] - a).cross(mesh.vertices[static_cast<std::size_t>(f[2])] - a);
    planes.normals.push_back(n);
    planes.offsets.push_back(n.dot(a));
  }
  return planes;
}

std::vector<std::uint8_t> faces_to_draw(const FacePlanes& planes, FaceCulling culling, const Eigen::Vector3d& camera_position) {
  std::vector<std::uint8_t> draw(planes.normals.size(), 1);
  if (culling == FaceCulling::none) return draw;
  for (std::size_t i = 0; i < draw.size(); ++i) {
    // The camera is on the side the normal points to when n · camera > n · a.
    const double side = planes.normals[i].dot(camera_position) - planes.offsets[i];
    draw[i] = culling == FaceCulling::keep_front ? side > 0.0 : side < 0.0;
  }
  return draw;
}

DepthWindow rasterise_depth(const std::vector<Eigen::Vector3d>& vertices_camera,
                            const std::vector<Eigen::Vector3i>& faces, const PinholeView& view, const std::vector<std::uint8_t>* draw) {
  const int n = view.size;
  std::vector<Eigen::Vector2d> screen(vertices_camera.size());
  std::vector<double> inverse_z(vertices_camera.size());
  double lo_x = std::numeric_limits<double>::infinity(), lo_y = lo_x, hi_x = -lo_x, hi_y = -lo_x;
  for (std::size_t i = 0; i < vertices_camera.size(); ++i) {
    const Eigen::Vector3d& p = vertices_camera[i];
    inverse_z[i] = 1.0 / p.z();
    screen[i] = {view.focal * p.x() * inverse_z[i] + view.centre, view.focal * p.y() * inverse_z[i] + view.centre};
    lo_x = std::min(lo_x, screen[i].x());
    lo_y = std::min(lo_y, screen[i].y());
    hi_x = std::max(hi_x, screen[i].x());
    hi_y = std::max(hi_y, screen[i].y());
  }
  DepthWindow out;
  if (vertices_camera.empty()) return out;
  out.x0 = std::clamp(static_cast<int>(std::floor(lo_x)) - 1, 0, n);
  out.y0 = std::clamp(static_cast<int>(std::floor(lo_y)) - 1, 0, n);
  out.width = std::clamp(static_cast<int>(std::ceil(hi_x)) + 2, 0, n) - out.x0;
  out.height = std::clamp(static_cast<int>(std::ceil(hi_y)) + 2, 0, n) - out.y0;
  if (out.width <= 0 || out.height <= 0) {
    out.width = out.height = 0;
    return out;
  }
  out.depth.assign(static_cast<std::size_t>(out.width) * out.height, std::numeric_limits<float>::infinity());
  const int x_end = out.x0 + out.width - 1, y_end = out.y0 + out.height - 1;
  std::vector<double> nearest_inverse(out.depth.size(), 0.0);

  for (std::size_t face = 0; face < faces.size(); ++face) {
    if (draw && !(*draw)[face]) continue;
    const Eigen::Vector3i& f = faces[face];
    const auto ia = static_cast<std::size_t>(f[0]), ib = static_cast<std::size_t>(f[1]), ic = static_cast<std::size_t>(f[2]);
    const Eigen::Vector2d a = screen[ia], b = screen[ib], c = screen[ic];
    // Most faces of a fine mesh are smaller than a pixel: those that cover no pixel centre of the
    // window go first, before any other arithmetic.
    const int x0 = std::max(out.x0, static_cast<int>(std::ceil(std::min({a.x(), b.x(), c.x()}))));
    const int x1 = std::min(x_end, static_cast<int>(std::floor(std::max({a.x(), b.x(), c.x()}))));
    if (x0 > x1) continue;
    const int y0 = std::max(out.y0, static_cast<int>(std::ceil(std::min({a.y(), b.y(), c.y()}))));
    const int y1 = std::min(y_end, static_cast<int>(std::floor(std::max({a.y(), b.y(), c.y()}))));
    if (y0 > y1) continue;
    const double area = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    if (std::abs(area) < 1e-12) continue;  // edge-on: covers no pixel centre of its own
    const double inv_area = 1.0 / area;
    // Barycentric weights are affine in the pixel position: w(x, y) = w0 + dx·x + dy·y, stepped
    // along each row. A pixel on an edge belongs to both neighbours, which leaves no cracks.
    const double wa_dx = (b.y() - c.y()) * inv_area, wa_dy = (c.x() - b.x()) * inv_area;
    const double wb_dx = (c.y() - a.y()) * inv_area, wb_dy = (a.x() - c.x()) * inv_area;
    const double wa_0 = (b.x() * c.y() - b.y() * c.x()) * inv_area;
    const double wb_0 = (c.x() * a.y() - c.y() * a.x()) * inv_area;
    // 1/z is affine in screen space, z is not.
    const double iz_a = inverse_z[ia], iz_b = inverse_z[ib], iz_c = inverse_z[ic];
    for (int y = y0; y <= y1; ++y) {
      int xs = x0, xe = x1;
      if (x1 - x0 > kWideRow) {
        // A long thin face covers a small part of its bounding box: only the row's span inside
        // all three edges is tested, widened by a pixel against rounding (the test stays exact).
        const double wa_row = wa_0 + wa_dy * y, wb_row = wb_0 + wb_dy * y;
        double lo = x0, hi = x1;
        clip_span(wa_row, wa_dx, lo, hi);
        clip_span(wb_row, wb_dx, lo, hi);
        clip_span(1.0 - wa_row - wb_row, -wa_dx - wb_dx, lo, hi);
        lo = std::min(lo, x1 + 2.0);  // bounded before the conversion to int
        hi = std::max(hi, x0 - 2.0);
        xs = std::max(x0, static_cast<int>(std::floor(lo)) - 1);
        xe = std::min(x1, static_cast<int>(std::ceil(hi)) + 1);
      }
      double wa = wa_0 + wa_dx * xs + wa_dy * y;
      double wb = wb_0 + wb_dx * xs + wb_dy * y;
      double* row = nearest_inverse.data() + static_cast<std::size_t>(y - out.y0) * out.width - out.x0;
      for (int x = xs; x <= xe; ++x, wa += wa_dx, wb += wb_dx) {
        const double wc = 1.0 - wa - wb;
        if (wa < 0.0 || wb < 0.0 || wc < 0.0) continue;
        // 1/z is affine in screen space, z is not; the nearest surface has the largest 1/z.
        row[x] = std::max(row[x], wa * iz_a + wb * iz_b + wc * iz_c);
      }
    }
  }
  for (std::size_t i = 0; i < out.depth.size(); ++i) {
    if (nearest_inverse[i] > 0.0) out.depth[i] = static_cast<float>(1.0 / nearest_inverse[i]);
  }
  return out;
}

}  // namespace ttool::track
