// Surface points at the zero crossings of the field along voxel edges. Linear interpolation of the
// node values gives the first guess; a few regula-falsi steps on the field itself remove the
// error of that interpolation where the field bends (silhouette corners, view switches).
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "carve_steps.hpp"

namespace ttool::mesh::hull_detail {

namespace {

struct NodeKeys {
  std::array<std::uint64_t, 3> stride{};
  std::uint64_t key(const Eigen::Vector3i& n) const {
    return static_cast<std::uint64_t>(n.x()) + stride[1] * static_cast<std::uint64_t>(n.y()) +
           stride[2] * static_cast<std::uint64_t>(n.z());
  }
  Eigen::Vector3i node(std::uint64_t key) const {
    return Eigen::Vector3i(static_cast<int>(key % stride[1]), static_cast<int>((key / stride[1]) % (stride[2] / stride[1])),
                           static_cast<int>(key / stride[2]));
  }
};

// Regula falsi (Illinois) on the segment a → b, where f(a) and f(b) have opposite signs.
Eigen::Vector3d refine_crossing(const HullField& field, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double fa,
                                double fb, int steps, double& value, std::size_t& evaluations) {
  double ta = 0.0;
  double tb = 1.0;
  double t = fa / (fa - fb);
  int last_side = 0;
  for (int s = 0; s < steps; ++s) {
    const double ft = field.evaluate(a + t * (b - a));
    ++evaluations;
    value = ft;
    if (ft == 0.0) return a + t * (b - a);
    if ((ft > 0.0) == (fa > 0.0)) {
      ta = t;
      fa = ft;
      if (last_side == -1) fb *= 0.5;
      last_side = -1;
    } else {
      tb = t;
      fb = ft;
      if (last_side == 1) fa *= 0.5;
      last_side = 1;
    }
    t = ta + (tb - ta) * fa / (fa - fb);
  }
  const Eigen::Vector3d p = a + t * (b - a);
  value = field.evaluate(p);
  ++evaluations;
  return p;
}

}  // namespace

SurfaceSamples sample_surface(const HullField& field, const GridFrame& frame, const std::vector<Eigen::Vector3i>& fine_cells) {
  SurfaceSamples samples;
  const Eigen::Vector3i cells = frame.cells(frame.levels);
  NodeKeys keys;
  keys.stride = {1, static_cast<std::uint64_t>(cells.x()) + 1,
                 (static_cast<std::uint64_t>(cells.x()) + 1) * (static_cast<std::uint64_t>(cells.y()) + 1)};

  std::vector<std::uint64_t> nodes;
  nodes.reserve(fine_cells.size() * 8);
  for (const Eigen::Vector3i& c : fine_cells) {
    for (int corner = 0; corner < 8; ++corner) {
      nodes.push_back(keys.key(c + Eigen::Vector3i(corner & 1, (corner >> 1) & 1, (corner >> 2) & 1)));
    }
  }
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());

  std::vector<double> values(nodes.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nodes.size(), 256), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t n = r.begin(); n != r.end(); ++n) values[n] = field.evaluate(frame.node(keys.node(nodes[n])));
  });
  samples.evaluations += nodes.size();

  const auto find = [&](std::uint64_t key) -> std::ptrdiff_t {
    const auto it = std::lower_bound(nodes.begin(), nodes.end(), key);
    return it != nodes.end() && *it == key ? it - nodes.begin() : -1;
  };
  // The evaluated node one step along axis `a` (dir = +1 or -1), else -1.
  const auto neighbour = [&](std::size_t n, int a, int dir) -> std::ptrdiff_t {
    const Eigen::Vector3i c = keys.node(nodes[n]);
    const int moved = c[a] + dir;
    if (moved < 0 || moved > cells[a]) return -1;
    const std::uint64_t stride = keys.stride[static_cast<std::size_t>(a)];
    return find(dir > 0 ? nodes[n] + stride : nodes[n] - stride);
  };
  // Node-grid differences: a cheap normal to choose the edge direction before any refinement.
  const auto node_gradient = [&](std::size_t n) {
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int a = 0; a < 3; ++a) {
      const std::ptrdiff_t up = neighbour(n, a, 1);
      const std::ptrdiff_t down = neighbour(n, a, -1);
      if (up >= 0 && down >= 0) g[a] = 0.5 * (values[static_cast<std::size_t>(up)] - values[static_cast<std::size_t>(down)]);
      else if (up >= 0) g[a] = values[static_cast<std::size_t>(up)] - values[n];
      else if (down >= 0) g[a] = values[n] - values[static_cast<std::size_t>(down)];
    }
    return g;
  };

  // Per node and axis: the index of the node across a kept crossing edge, else -1.
  std::vector<std::array<std::ptrdiff_t, 3>> partner(nodes.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nodes.size(), 256), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t n = r.begin(); n != r.end(); ++n) {
      partner[n] = {-1, -1, -1};
      for (int a = 0; a < 3; ++a) {
        const std::ptrdiff_t m = neighbour(n, a, 1);
        if (m < 0 || (values[n] > 0.0) == (values[static_cast<std::size_t>(m)] > 0.0)) continue;
        const Eigen::Vector3d g = node_gradient(n) + node_gradient(static_cast<std::size_t>(m));
        Eigen::Vector3d::Index dominant = a;
        g.cwiseAbs().maxCoeff(&dominant);
        if (dominant == a) partner[n][static_cast<std::size_t>(a)] = m;
      }
    }
  });

  std::vector<std::size_t> first(nodes.size() + 1, 0);
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    first[n + 1] = first[n] + static_cast<std::size_t>(std::count_if(partner[n].begin(), partner[n].end(), [](std::ptrdiff_t m) { return m >= 0; }));
  }
  samples.points.resize(first.back());
  samples.normals.resize(first.back());
  const double step = 0.5 * frame.voxel;
  std::vector<std::size_t> evaluations(nodes.size(), 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nodes.size(), 256), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t n = r.begin(); n != r.end(); ++n) {
      std::size_t slot = first[n];
      for (int a = 0; a < 3; ++a) {
        const std::ptrdiff_t m = partner[n][static_cast<std::size_t>(a)];
        if (m < 0) continue;
        const Eigen::Vector3d pa = frame.node(keys.node(nodes[n]));
        const Eigen::Vector3d pb = frame.node(keys.node(nodes[static_cast<std::size_t>(m)]));
        double value = 0.0;
        const Eigen::Vector3d p =
            refine_crossing(field, pa, pb, values[n], values[static_cast<std::size_t>(m)], 2, value, evaluations[n]);
        Eigen::Vector3d normal = field.gradient(p, value, step);
        evaluations[n] += 3;
        if (normal.isZero()) {
          normal = Eigen::Vector3d::Zero();
          normal[a] = values[static_cast<std::size_t>(m)] > values[n] ? 1.0 : -1.0;
        }
        samples.points[slot] = p;
        samples.normals[slot] = normal;
        ++slot;
      }
    }
  });
  for (const std::size_t e : evaluations) samples.evaluations += e;
  return samples;
}

}  // namespace ttool::mesh::hull_detail
