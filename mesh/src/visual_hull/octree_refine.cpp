// Coarse-to-fine: a cell whose centre value exceeds what the field can change within the cell is
// wholly inside or outside; only the others are split, down to the voxels along the surface.
#include <tbb/parallel_for.h>

#include <cmath>

#include "carve_steps.hpp"

namespace ttool::mesh::hull_detail {

namespace {

void fill_block(OccupancyGrid& grid, const Eigen::Vector3i& first, int side) {
  for (int k = first.z(); k < first.z() + side; ++k)
    for (int j = first.y(); j < first.y() + side; ++j)
      for (int i = first.x(); i < first.x() + side; ++i) grid.occupied[grid.index(i, j, k)] = 1;
}

}  // namespace

OctreeResult refine_octree(const HullField& field, const GridFrame& frame) {
  OctreeResult result;
  OccupancyGrid& occupancy = result.occupancy;
  occupancy.origin_mm = frame.origin;
  occupancy.cell_mm = frame.cell_mm(frame.occupancy_level);
  occupancy.size = frame.cells(frame.occupancy_level);
  occupancy.occupied.assign(static_cast<std::size_t>(occupancy.size.prod()), 0);

  std::vector<Eigen::Vector3i> cells;
  const Eigen::Vector3i roots = frame.root_cells;
  cells.reserve(static_cast<std::size_t>(roots.prod()));
  for (int k = 0; k < roots.z(); ++k)
    for (int j = 0; j < roots.y(); ++j)
      for (int i = 0; i < roots.x(); ++i) cells.emplace_back(i, j, k);

  std::vector<double> values;
  for (int level = 0; level <= frame.levels; ++level) {
    values.resize(cells.size());
    const double reach = frame.lipschitz * frame.cell_mm(level) * std::sqrt(3.0) / 2.0;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cells.size(), 256), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t c = r.begin(); c != r.end(); ++c) values[c] = field.evaluate_bounded(frame.cell_centre(level, cells[c]), reach);
    });
    result.evaluations += cells.size();
    std::vector<Eigen::Vector3i> next;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const double f = values[c];
      const Eigen::Vector3i& cell = cells[c];
      if (f < -reach) {
        if (level <= frame.occupancy_level) {
          const int side = 1 << (frame.occupancy_level - level);
          fill_block(occupancy, cell * side, side);
        }
        continue;
      }
      if (f > reach) continue;
      if (level == frame.occupancy_level && f <= 0.0) occupancy.occupied[occupancy.index(cell.x(), cell.y(), cell.z())] = 1;
      if (level == frame.levels) {
        result.fine_cells.push_back(cell);
        continue;
      }
      for (int child = 0; child < 8; ++child) {
        next.emplace_back(2 * cell.x() + (child & 1), 2 * cell.y() + ((child >> 1) & 1), 2 * cell.z() + ((child >> 2) & 1));
      }
    }
    cells.swap(next);
  }
  return result;
}

}  // namespace ttool::mesh::hull_detail
