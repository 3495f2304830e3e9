#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "ttool/core/error.hpp"
#include "ttool/mesh/plate.hpp"

namespace ttool::mesh {

namespace {

struct Moments {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
};

Moments moments(const std::vector<Eigen::Vector3d>& points) {
  Moments m;
  for (const auto& p : points) m.mean += p / static_cast<double>(points.size());
  for (const auto& p : points) m.scatter += (p - m.mean) * (p - m.mean).transpose();
  return m;
}

Eigen::Vector3d least_spread(const Eigen::Matrix3d& scatter) {
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().col(0).normalized();
}

// A cell centre within one cell of the plane may miss a thin lens, so any neighbour counts.
bool near_region(const OccupancyGrid& region, const Eigen::Vector3d& p) {
  const Eigen::Vector3i c = region.cell_of(p);
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (region.at(c.x() + dx, c.y() + dy, c.z() + dz)) return true;
  return false;
}

std::vector<Eigen::Vector3d> occupied_centres(const OccupancyGrid& region) {
  std::vector<Eigen::Vector3d> cells;
  for (int k = 0; k < region.size.z(); ++k)
    for (int j = 0; j < region.size.y(); ++j)
      for (int i = 0; i < region.size.x(); ++i)
        if (region.occupied[region.index(i, j, k)]) cells.push_back(region.centre(i, j, k));
  return cells;
}

void require_plate_cells(std::size_t cells) {
  if (cells < 3) {
    throw Error(fmt::format("fit_plate_midplane: the carved region holds {} cells, too few for a plate; check the masks.",
                            cells));
  }
}

// A plate's section across the up direction is a strip; a round shank's is a disc. A slab counts
// as flat when the spread of its cells across its long direction is under this share of the spread
// along it (a 25 x 5.6 mm carved spade paddle: 0.22; a round shank: 1).
constexpr double kFlatSpreadRatio = 0.4;
constexpr double kSlabMm = 1.0;
// A tool flat over most of its height is a plate throughout: a blade's slabs just above the stand
// also hold the stand's corners (the roof trim), which are not flat but must be pressed too.
constexpr double kPlateShare = 0.75;

struct FlatSlabs {
  double base_mm = 0.0;     // height of slab 0
  std::vector<char> flat;   // per slab of kSlabMm along `up`
  // Surface points lie up to half a cell beyond the cells' centres: they take the end slab's flag.
  bool contains(double height) const {
    if (flat.empty()) return false;
    const long k = static_cast<long>(std::floor((height - base_mm) / kSlabMm));
    return flat[static_cast<std::size_t>(std::clamp(k, 0L, static_cast<long>(flat.size()) - 1))] != 0;
  }
};

// Which heights of the carved region are flat: a blade standing in the stand is flat at every
// height, a spade bit only above its shank, where the paddle is.
FlatSlabs flat_slabs(const std::vector<Eigen::Vector3d>& cells, const Eigen::Vector3d& up) {
  FlatSlabs slabs;
  if (cells.empty()) return slabs;
  double lowest = cells.front().dot(up), highest = lowest;
  for (const auto& c : cells) {
    lowest = std::min(lowest, c.dot(up));
    highest = std::max(highest, c.dot(up));
  }
  slabs.base_mm = lowest;
  const auto count = static_cast<std::size_t>(std::floor((highest - lowest) / kSlabMm)) + 1;
  std::vector<std::vector<Eigen::Vector3d>> by_slab(count);
  for (const auto& c : cells) by_slab[std::min(count - 1, static_cast<std::size_t>((c.dot(up) - lowest) / kSlabMm))].push_back(c);
  slabs.flat.assign(count, 0);
  std::size_t filled = 0, flat = 0;
  // The section's scatter across `up`: the (thin) slab's own direction projected out.
  const Eigen::Matrix3d project = Eigen::Matrix3d::Identity() - up * up.transpose();
  for (std::size_t k = 0; k < count; ++k) {
    if (by_slab[k].size() < 3) continue;
    const Moments m = moments(by_slab[k]);
    const Eigen::Matrix3d across = project * m.scatter * project;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(across);
    const double along = eig.eigenvalues()(2), narrow = eig.eigenvalues()(1);
    slabs.flat[k] = along > 0.0 && std::sqrt(std::max(narrow, 0.0) / along) < kFlatSpreadRatio;
    ++filled;
    flat += slabs.flat[k] ? 1 : 0;
  }
  if (filled > 0 && static_cast<double>(flat) >= kPlateShare * static_cast<double>(filled))
    std::fill(slabs.flat.begin(), slabs.flat.end(), 1);
  return slabs;
}

// The mid-plane of cells (centres) of size cell_mm; at least 3 of them.
PlateFit fit_to_cells(const std::vector<Eigen::Vector3d>& cells, double cell_mm) {
  const Moments all = moments(cells);
  PlateFit fit;
  fit.normal = least_spread(all.scatter);
  fit.centre_mm = all.mean;
  // The lens is thick in the middle and thin at the rim, so its cells' mean is pulled toward
  // wherever more of it was left; the middles of its columns along the normal are not.
  const Eigen::Vector3d u = fit.normal.unitOrthogonal();
  const Eigen::Vector3d v = fit.normal.cross(u);
  std::map<std::pair<long, long>, std::pair<double, double>> columns;  // (u, v) bin -> (min, max) height
  double lowest = 0.0, highest = 0.0;
  for (const auto& c : cells) {
    const Eigen::Vector3d d = c - all.mean;
    const std::pair<long, long> bin{std::lround(d.dot(u) / cell_mm), std::lround(d.dot(v) / cell_mm)};
    const double h = d.dot(fit.normal);
    auto [it, fresh] = columns.emplace(bin, std::make_pair(h, h));
    if (!fresh) it->second = {std::min(it->second.first, h), std::max(it->second.second, h)};
    lowest = std::min(lowest, h);
    highest = std::max(highest, h);
  }
  fit.hull_thickness_mm = highest - lowest + cell_mm;
  std::vector<Eigen::Vector3d> middles;
  for (const auto& [bin, span] : columns) {
    middles.push_back(all.mean + cell_mm * (bin.first * u + bin.second * v) +
                      0.5 * (span.first + span.second) * fit.normal);
  }
  if (middles.size() >= 3) {
    const Moments mid = moments(middles);
    Eigen::Vector3d n = least_spread(mid.scatter);
    if (n.dot(fit.normal) < 0.0) n = -n;
    fit.normal = n;
    fit.centre_mm = mid.mean;
  }
  return fit;
}

}  // namespace

PlateFit fit_plate_midplane(const OccupancyGrid& region) {
  const std::vector<Eigen::Vector3d> cells = occupied_centres(region);
  require_plate_cells(cells.size());
  return fit_to_cells(cells, region.cell_mm);
}

PlateFit press_into_plate(IsolatedTool& tool, double thickness_mm) {
  if (!(std::isfinite(thickness_mm) && thickness_mm > 0.0)) {
    throw Error(fmt::format("the plate thickness {} mm is not a thickness; give the blade's thickness in mm as a "
                            "calliper measures it, e.g. --plate-thickness 1.4.",
                            thickness_mm));
  }
  const std::vector<Eigen::Vector3d> cells = occupied_centres(tool.region);
  require_plate_cells(cells.size());
  const FlatSlabs slabs = flat_slabs(cells, tool.up);
  std::vector<Eigen::Vector3d> flat_cells;
  for (const auto& c : cells)
    if (slabs.contains(c.dot(tool.up))) flat_cells.push_back(c);
  if (flat_cells.size() < 3) {
    throw Error(fmt::format("--plate-thickness {} mm was given but no part of the carved tool is flat (every section "
                            "across it is as wide one way as the other); leave the option out for a round tool.",
                            thickness_mm));
  }
  PlateFit fit = fit_to_cells(flat_cells, tool.region.cell_mm);
  fit.thickness_mm = thickness_mm;
  for (char f : slabs.flat) fit.flat_height_mm += f ? kSlabMm : 0.0;
  const double half = 0.5 * thickness_mm;
  const bool with_normals = tool.normals.size() == tool.points.size();
  std::size_t kept = 0;
  for (std::size_t i = 0; i < tool.points.size(); ++i) {
    Eigen::Vector3d p = tool.points[i];
    Eigen::Vector3d n = with_normals ? tool.normals[i] : Eigen::Vector3d::Zero();
    const double h = (p - fit.centre_mm).dot(fit.normal);
    if (std::abs(h) > half && slabs.contains(p.dot(tool.up))) {
      // Off the plane the lens reaches beyond the blade's outline (only the views that see that
      // point edge-on could carve it); the outline is where the lens crosses the mid-plane.
      const Eigen::Vector3d on_mid_plane = p - h * fit.normal;
      if (!near_region(tool.region, on_mid_plane)) {
        ++fit.points_dropped;
        continue;
      }
      const double side = h > 0.0 ? 1.0 : -1.0;
      p -= (h - side * half) * fit.normal;
      n = side * fit.normal;
      ++fit.points_pressed;
    }
    tool.points[kept] = p;
    if (with_normals) tool.normals[kept] = n;
    ++kept;
  }
  tool.points.resize(kept);
  if (with_normals) tool.normals.resize(kept);
  return fit;
}

}  // namespace ttool::mesh
