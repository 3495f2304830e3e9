// After a flat cut at a stand height the user measured: the hull above the stand's face still
// holds the roof no camera can carve (they all look down on the face), and the cut face holds no
// surface points, so the wrap would leak into the tool through it. The roof is trimmed to the
// tool's section just above it (the shank enters the stand straight), its sides are the true
// side points of that section copied down, and the cut face is filled with cap points.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_set>

#include "../perpendicular_plane.hpp"
#include "isolate_steps.hpp"

namespace ttool::mesh::isolate_detail {

namespace {

// A cell's column across `up`: for the usual axis-aligned `up` it is exactly its (i, j) column,
// because cell centres sit half a cell from the lattice lines measured from the grid origin.
std::int64_t column_key(const OccupancyGrid& grid, const PerpendicularPlane& axes, const Eigen::Vector3d& centre) {
  const Eigen::Vector3d d = (centre - grid.origin_mm) / grid.cell_mm;
  const auto a = static_cast<std::int64_t>(std::floor(d.dot(axes.u)));
  const auto b = static_cast<std::int64_t>(std::floor(d.dot(axes.w)));
  return (a + (std::int64_t(1) << 30)) * (std::int64_t(1) << 31) + (b + (std::int64_t(1) << 30));
}

}  // namespace

void trim_roof(OccupancyGrid& region, const Eigen::Vector3d& up, double cut_height, double roof_top) {
  if (!(roof_top > cut_height)) return;
  const PerpendicularPlane axes = perpendicular_plane(up);
  // The tool's section: the first two cell layers at and above the roof's top.
  std::unordered_set<std::int64_t> footprint;
  for (int k = 0; k < region.size.z(); ++k)
    for (int j = 0; j < region.size.y(); ++j)
      for (int i = 0; i < region.size.x(); ++i) {
        if (!region.occupied[region.index(i, j, k)]) continue;
        const Eigen::Vector3d c = region.centre(i, j, k);
        const double h = c.dot(up);
        if (h >= roof_top && h < roof_top + 2.0 * region.cell_mm) footprint.insert(column_key(region, axes, c));
      }
  for (int k = 0; k < region.size.z(); ++k)
    for (int j = 0; j < region.size.y(); ++j)
      for (int i = 0; i < region.size.x(); ++i) {
        const std::size_t index = region.index(i, j, k);
        if (!region.occupied[index]) continue;
        const Eigen::Vector3d c = region.centre(i, j, k);
        const double h = c.dot(up);
        if (h >= cut_height && h < roof_top && !footprint.count(column_key(region, axes, c))) region.occupied[index] = 0;
      }
}

RoofTrim close_given_cut(const OccupancyGrid& region, const Eigen::Vector3d& up, double cut_height, double roof_top,
                         double point_spacing, std::vector<Eigen::Vector3d>& points,
                         std::vector<Eigen::Vector3d>& normals) {
  RoofTrim added;
  const double band = std::max(region.cell_mm, 2.0 * point_spacing);
  // Side points: those of a band just above the roof with normals across `up`, copied down a band
  // at a time, so the trimmed zone gets the section's true (sub-voxel) outline at the same density.
  constexpr double kSideNormal = 0.7;  // |n . up| below this: a side, not a face looking up or down
  if (roof_top > cut_height) {
    const std::size_t n = points.size();
    for (std::size_t i = 0; i < n; ++i) {
      const double h = points[i].dot(up);
      if (h < roof_top || h >= roof_top + band || std::abs(normals[i].dot(up)) > kSideNormal) continue;
      for (double shift = band; h - shift >= cut_height; shift += band) {
        points.push_back(points[i] - shift * up);
        normals.push_back(normals[i]);
        ++added.side_points;
      }
    }
  }
  // The outline at the cut: side points in the band above it, in the plane across `up`.
  const PerpendicularPlane axes = perpendicular_plane(up);
  std::vector<Eigen::Vector2d> outline, outward;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double h = points[i].dot(up);
    if (h < cut_height || h >= cut_height + band || std::abs(normals[i].dot(up)) > kSideNormal) continue;
    const Eigen::Vector2d n(normals[i].dot(axes.u), normals[i].dot(axes.w));
    if (!(n.norm() > 1e-6)) continue;
    outline.emplace_back(points[i].dot(axes.u), points[i].dot(axes.w));
    outward.push_back(n.normalized());
  }
  if (outline.empty() || region.count() == 0) return added;
  Eigen::Vector2d low = outline.front(), high = outline.front();
  for (const auto& q : outline) {
    low = low.cwiseMin(q);
    high = high.cwiseMax(q);
  }
  // Cap points on a square lattice over the outline, kept where the nearest outline point's
  // normal says "inside", and never closer than half a spacing to the outline (the wrap's
  // corner comes from the side points there).
  const Eigen::Vector3d on_cut = cut_height * up;
  for (double a = low.x() + 0.5 * point_spacing; a < high.x(); a += point_spacing)
    for (double b = low.y() + 0.5 * point_spacing; b < high.y(); b += point_spacing) {
      const Eigen::Vector2d q(a, b);
      double best = std::numeric_limits<double>::infinity();
      std::size_t nearest = 0;
      for (std::size_t k = 0; k < outline.size(); ++k) {
        const double d = (q - outline[k]).squaredNorm();
        if (d < best) {
          best = d;
          nearest = k;
        }
      }
      if ((q - outline[nearest]).dot(outward[nearest]) >= 0.0 || best < 0.25 * point_spacing * point_spacing) continue;
      points.push_back(on_cut + a * axes.u + b * axes.w);
      normals.push_back(-up);
      ++added.cap_points;
    }
  return added;
}

}  // namespace ttool::mesh::isolate_detail
