#pragma once
// A hash grid of point indices in cubic cells, for radius queries over surface points (the
// isolation's gap fill, the point-cloud fusion). Holds a reference to the points.
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <unordered_map>
#include <vector>

namespace ttool::mesh {

class PointGrid {
 public:
  PointGrid(const std::vector<Eigen::Vector3d>& points, double cell) : points_(points), cell_(cell) {
    for (std::size_t i = 0; i < points.size(); ++i) cells_[key(cell_of(points[i]))].push_back(i);
  }
  // Calls f(i) for every point i within `radius` of q; stops early when f returns true (for a
  // `void` f, visits them all). Returns whether it stopped early.
  template <typename F>
  bool for_each_near(const Eigen::Vector3d& q, double radius, F&& f) const {
    const int reach = static_cast<int>(std::ceil(radius / cell_));
    const Eigen::Vector3i c = cell_of(q);
    for (int dz = -reach; dz <= reach; ++dz)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx) {
          const auto it = cells_.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == cells_.end()) continue;
          for (const std::size_t i : it->second) {
            if ((points_[i] - q).squaredNorm() > radius * radius) continue;
            if constexpr (std::is_same_v<decltype(f(i)), bool>) {
              if (f(i)) return true;
            } else {
              f(i);
            }
          }
        }
    return false;
  }
  bool any_near(const Eigen::Vector3d& q, double radius) const {
    return for_each_near(q, radius, [](std::size_t) { return true; });
  }

 private:
  Eigen::Vector3i cell_of(const Eigen::Vector3d& p) const { return (p / cell_).array().floor().cast<int>(); }
  static std::int64_t key(const Eigen::Vector3i& c) {
    return ((static_cast<std::int64_t>(c.x()) + (1 << 20)) << 42) ^ ((static_cast<std::int64_t>(c.y()) + (1 << 20)) << 21) ^
           (static_cast<std::int64_t>(c.z()) + (1 << 20));
  }
  const std::vector<Eigen::Vector3d>& points_;
  double cell_;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells_;
};

}  // namespace ttool::mesh
