// The sub-voxel surface points can leave holes (where the octree judged a cell wholly inside or
// outside, or where the surface runs along a voxel edge), and the alpha wrap's ball slips through
// any hole wider than 2 alpha (about 1.5 mm) into the solid: the wrap then closes round both
// sides of the point shell, a thin double skin instead of a solid. The occupancy grid is closed,
// so its boundary faces (between a kept cell and an empty one) are put into every such hole: a
// face centre is within half a cell of the surface, coarse, but it keeps the ball out.
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "isolate_steps.hpp"

namespace ttool::mesh::isolate_detail {

namespace {

std::int64_t bucket_key(const Eigen::Vector3d& p, double size) {
  const auto a = static_cast<std::int64_t>(std::floor(p.x() / size)) + (1 << 20);
  const auto b = static_cast<std::int64_t>(std::floor(p.y() / size)) + (1 << 20);
  const auto c = static_cast<std::int64_t>(std::floor(p.z() / size)) + (1 << 20);
  return (a << 42) | (b << 21) | c;
}

}  // namespace

std::size_t fill_point_gaps(const OccupancyGrid& region, double gap_mm, std::vector<Eigen::Vector3d>& points,
                            std::vector<Eigen::Vector3d>& normals) {
  if (region.occupied.empty() || !(gap_mm > 0.0)) return 0;
  // Points bucketed at the gap size: a point within gap_mm of q lies in q's bucket or a neighbour.
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> buckets;
  buckets.reserve(points.size() / 4 + 1);
  for (std::size_t i = 0; i < points.size(); ++i) buckets[bucket_key(points[i], gap_mm)].push_back(static_cast<std::uint32_t>(i));
  auto covered = [&](const Eigen::Vector3d& q) {
    const Eigen::Vector3d cell = (q / gap_mm).array().floor();
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Eigen::Vector3d c = (cell + Eigen::Vector3d(dx, dy, dz) + Eigen::Vector3d::Constant(0.5)) * gap_mm;
          const auto it = buckets.find(bucket_key(c, gap_mm));
          if (it == buckets.end()) continue;
          for (const std::uint32_t i : it->second) {
            if ((points[i] - q).squaredNorm() <= gap_mm * gap_mm) return true;
          }
        }
    return false;
  };
  const std::size_t before = points.size();
  std::vector<Eigen::Vector3d> added, added_normals;
  const Eigen::Vector3i steps[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int k = 0; k < region.size.z(); ++k)
    for (int j = 0; j < region.size.y(); ++j)
      for (int i = 0; i < region.size.x(); ++i) {
        if (!region.occupied[region.index(i, j, k)]) continue;
        for (const Eigen::Vector3i& s : steps) {
          if (region.at(i + s.x(), j + s.y(), k + s.z())) continue;
          const Eigen::Vector3d n = s.cast<double>();
          const Eigen::Vector3d q = region.centre(i, j, k) + 0.5 * region.cell_mm * n;
          if (covered(q)) continue;
          added.push_back(q);
          added_normals.push_back(n);
        }
      }
  points.insert(points.end(), added.begin(), added.end());
  normals.insert(normals.end(), added_normals.begin(), added_normals.end());
  return points.size() - before;
}

}  // namespace ttool::mesh::isolate_detail
