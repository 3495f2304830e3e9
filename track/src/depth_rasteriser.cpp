#include "depth_rasteriser.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ttool::track {

std::vector<float> rasterise_depth(const std::vector<Eigen::Vector3d>& vertices_camera,
                                   const std::vector<Eigen::Vector3i>& faces, const PinholeView& view) {
  const int n = view.size;
  std::vector<float> depth(static_cast<std::size_t>(n) * n, std::numeric_limits<float>::infinity());
  std::vector<Eigen::Vector2d> screen(vertices_camera.size());
  std::vector<double> inverse_z(vertices_camera.size());
  for (std::size_t i = 0; i < vertices_camera.size(); ++i) {
    const Eigen::Vector3d& p = vertices_camera[i];
    inverse_z[i] = 1.0 / p.z();
    screen[i] = {view.focal * p.x() * inverse_z[i] + view.centre, view.focal * p.y() * inverse_z[i] + view.centre};
  }
  for (const auto& f : faces) {
    const auto ia = static_cast<std::size_t>(f[0]), ib = static_cast<std::size_t>(f[1]), ic = static_cast<std::size_t>(f[2]);
    const Eigen::Vector2d a = screen[ia], b = screen[ib], c = screen[ic];
    const double area = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    if (std::abs(area) < 1e-12) continue;  // edge-on: covers no pixel centre of its own
    const int x0 = std::max(0, static_cast<int>(std::ceil(std::min({a.x(), b.x(), c.x()}))));
    const int x1 = std::min(n - 1, static_cast<int>(std::floor(std::max({a.x(), b.x(), c.x()}))));
    const int y0 = std::max(0, static_cast<int>(std::ceil(std::min({a.y(), b.y(), c.y()}))));
    const int y1 = std::min(n - 1, static_cast<int>(std::floor(std::max({a.y(), b.y(), c.y()}))));
    const double inv_area = 1.0 / area;
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const Eigen::Vector2d p(x, y);
        // Barycentric weights from signed edge functions; a pixel on an edge belongs to both
        // neighbours, which leaves no cracks in the silhouette.
        const double wa = ((b - p).x() * (c - p).y() - (b - p).y() * (c - p).x()) * inv_area;
        const double wb = ((c - p).x() * (a - p).y() - (c - p).y() * (a - p).x()) * inv_area;
        const double wc = 1.0 - wa - wb;
        if (wa < 0.0 || wb < 0.0 || wc < 0.0) continue;
        // 1/z is affine in screen space, z is not.
        const double z = 1.0 / (wa * inverse_z[ia] + wb * inverse_z[ib] + wc * inverse_z[ic]);
        float& d = depth[static_cast<std::size_t>(y) * n + x];
        d = std::min(d, static_cast<float>(z));
      }
    }
  }
  return depth;
}

}  // namespace ttool::track
