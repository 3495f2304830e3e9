// The sub-voxel surface points can leave holes (where the octree judged a cell wholly inside or
// outside, or where the surface runs along a voxel edge), and the alpha wrap's ball slips through
// any hole wider than 2 alpha (about 1.5 mm) into the solid: the wrap then closes round both
// sides of the point shell, a thin double skin instead of a solid. The occupancy grid is closed,
// so its boundary faces (between a kept cell and an empty one) are put into every such hole: a
// face centre is within half a cell of the surface, coarse, but it keeps the ball out.
#include "../point_grid.hpp"
#include "isolate_steps.hpp"

namespace ttool::mesh::isolate_detail {

std::size_t fill_point_gaps(const OccupancyGrid& region, double gap_mm, std::vector<Eigen::Vector3d>& points,
                            std::vector<Eigen::Vector3d>& normals) {
  if (region.occupied.empty() || !(gap_mm > 0.0)) return 0;
  // Points bucketed at the gap size: a point within gap_mm of q lies in q's cell or a neighbour.
  const PointGrid grid(points, gap_mm);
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
          if (grid.any_near(q, gap_mm)) continue;
          added.push_back(q);
          added_normals.push_back(n);
        }
      }
  points.insert(points.end(), added.begin(), added.end());
  normals.insert(normals.end(), added_normals.begin(), added_normals.end());
  return points.size() - before;
}

}  // namespace ttool::mesh::isolate_detail
