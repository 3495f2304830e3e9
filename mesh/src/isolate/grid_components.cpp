#include <algorithm>
#include <limits>

#include "isolate_steps.hpp"

namespace ttool::mesh::isolate_detail {

Components connected_components(const OccupancyGrid& grid) {
  Components parts;
  parts.label.assign(grid.occupied.size(), 0);
  parts.size.push_back(0);
  std::vector<Eigen::Vector3i> stack;
  for (int k = 0; k < grid.size.z(); ++k)
    for (int j = 0; j < grid.size.y(); ++j)
      for (int i = 0; i < grid.size.x(); ++i) {
        const std::size_t start = grid.index(i, j, k);
        if (!grid.occupied[start] || parts.label[start]) continue;
        const auto label = static_cast<std::uint32_t>(parts.size.size());
        std::size_t count = 0;
        parts.label[start] = label;
        stack.emplace_back(i, j, k);
        while (!stack.empty()) {
          const Eigen::Vector3i c = stack.back();
          stack.pop_back();
          ++count;
          for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
              for (int dx = -1; dx <= 1; ++dx) {
                const Eigen::Vector3i n = c + Eigen::Vector3i(dx, dy, dz);
                if (!grid.at(n.x(), n.y(), n.z())) continue;
                const std::size_t index = grid.index(n.x(), n.y(), n.z());
                if (parts.label[index]) continue;
                parts.label[index] = label;
                stack.push_back(n);
              }
        }
        parts.size.push_back(count);
      }
  return parts;
}

std::uint32_t largest_component(const Components& parts) {
  std::uint32_t best = 0;
  for (std::uint32_t l = 1; l < parts.size.size(); ++l) {
    if (best == 0 || parts.size[l] > parts.size[best]) best = l;
  }
  return best;
}

std::uint32_t highest_standing_component(const OccupancyGrid& grid, const Components& parts, const Eigen::Vector3d& up,
                                        double standing_below) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> top(parts.size.size(), -inf), bottom(parts.size.size(), inf);
  for (int k = 0; k < grid.size.z(); ++k)
    for (int j = 0; j < grid.size.y(); ++j)
      for (int i = 0; i < grid.size.x(); ++i) {
        const std::uint32_t label = parts.label[grid.index(i, j, k)];
        if (label == 0) continue;
        const double height = grid.centre(i, j, k).dot(up);
        top[label] = std::max(top[label], height);
        bottom[label] = std::min(bottom[label], height);
      }
  // A tooth tip or a speck the carving left loose floats; the tool and its stand stand on the board.
  bool any_standing = false;
  for (std::uint32_t l = 1; l < parts.size.size(); ++l) any_standing |= bottom[l] < standing_below;
  std::uint32_t best = 0;
  for (std::uint32_t l = 1; l < parts.size.size(); ++l) {
    if (any_standing && !(bottom[l] < standing_below)) continue;
    if (best == 0 || top[l] > top[best] || (top[l] == top[best] && parts.size[l] > parts.size[best])) best = l;
  }
  return best;
}

OccupancyGrid keep_component(const OccupancyGrid& grid, const Components& parts, std::uint32_t label) {
  OccupancyGrid kept = grid;
  for (std::size_t c = 0; c < kept.occupied.size(); ++c) kept.occupied[c] = label != 0 && parts.label[c] == label ? 1 : 0;
  return kept;
}

}  // namespace ttool::mesh::isolate_detail
