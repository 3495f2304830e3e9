#include "surface_samples.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace ttool::mesh::compare_detail {

UnitRandom::UnitRandom(std::uint64_t seed) : state_(seed) {}

// splitmix64: tiny, well mixed, and its output is specified bit for bit.
double UnitRandom::next() {
  std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

std::vector<Eigen::Vector3d> sample_surface(const TriangleMesh& mesh, int count, std::uint64_t seed) {
  std::vector<double> cumulative;
  cumulative.reserve(mesh.faces.size());
  double total = 0.0;
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices[f[0]];
    total += 0.5 * (mesh.vertices[f[1]] - a).cross(mesh.vertices[f[2]] - a).norm();
    cumulative.push_back(total);
  }
  std::vector<Eigen::Vector3d> samples;
  if (!(total > 0.0) || count <= 0) return samples;
  samples.reserve(static_cast<std::size_t>(count));
  UnitRandom random(seed);
  for (int i = 0; i < count; ++i) {
    const double pick = random.next() * total;
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), pick);
    const std::size_t face = std::min<std::size_t>(static_cast<std::size_t>(it - cumulative.begin()), mesh.faces.size() - 1);
    const auto& f = mesh.faces[face];
    // Uniform on the triangle: the square root folds the unit square onto it without bias.
    const double r1 = std::sqrt(random.next()), r2 = random.next();
    samples.push_back((1.0 - r1) * mesh.vertices[f[0]] + r1 * (1.0 - r2) * mesh.vertices[f[1]] +
                      r1 * r2 * mesh.vertices[f[2]]);
  }
  return samples;
}

}  // namespace ttool::mesh::compare_detail
