#include "noise.hpp"

#include <cmath>

namespace ttool::render {
namespace {

float fade(float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }

float lattice_dot(int x, int y, int z, std::uint32_t seed, float dx, float dy, float dz) {
  // A 32-bit integer hash of the lattice point (xorshift-multiply rounds): cheap, and good enough
  // to pick one of 12 gradients.
  std::uint32_t h = seed ^ (static_cast<std::uint32_t>(x) * 0x8DA6B343u) ^
                    (static_cast<std::uint32_t>(y) * 0xD8163841u) ^ (static_cast<std::uint32_t>(z) * 0xCB1AB31Fu);
  h ^= h >> 16;
  h *= 0x7FEB352Du;
  h ^= h >> 15;
  h *= 0x846CA68Bu;
  h ^= h >> 16;
  // One of the 12 cube-edge directions, as in Perlin's improved noise.
  switch (h % 12u) {
    case 0:
      return dx + dy;
    case 1:
      return -dx + dy;
    case 2:
      return dx - dy;
    case 3:
      return -dx - dy;
    case 4:
      return dx + dz;
    case 5:
      return -dx + dz;
    case 6:
      return dx - dz;
    case 7:
      return -dx - dz;
    case 8:
      return dy + dz;
    case 9:
      return -dy + dz;
    case 10:
      return dy - dz;
    default:
      return -dy - dz;
  }
}

float lerp(float a, float b, float t) { return a + t * (b - a); }

}  // namespace

float gradient_noise(const Eigen::Vector3f& p, std::uint32_t seed) {
  const float fx = std::floor(p.x());
  const float fy = std::floor(p.y());
  const float fz = std::floor(p.z());
  const int x = static_cast<int>(fx);
  const int y = static_cast<int>(fy);
  const int z = static_cast<int>(fz);
  const float dx = p.x() - fx;
  const float dy = p.y() - fy;
  const float dz = p.z() - fz;
  const float u = fade(dx);
  const float v = fade(dy);
  const float w = fade(dz);
  const float x00 = lerp(lattice_dot(x, y, z, seed, dx, dy, dz), lattice_dot(x + 1, y, z, seed, dx - 1, dy, dz), u);
  const float x10 =
      lerp(lattice_dot(x, y + 1, z, seed, dx, dy - 1, dz), lattice_dot(x + 1, y + 1, z, seed, dx - 1, dy - 1, dz), u);
  const float x01 =
      lerp(lattice_dot(x, y, z + 1, seed, dx, dy, dz - 1), lattice_dot(x + 1, y, z + 1, seed, dx - 1, dy, dz - 1), u);
  const float x11 = lerp(lattice_dot(x, y + 1, z + 1, seed, dx, dy - 1, dz - 1),
                         lattice_dot(x + 1, y + 1, z + 1, seed, dx - 1, dy - 1, dz - 1), u);
  return lerp(lerp(x00, x10, v), lerp(x01, x11, v), w);
}

float fractal_noise(const Eigen::Vector3f& p, int octaves, std::uint32_t seed) {
  float sum = 0.0f;
  float amplitude = 1.0f;
  float norm = 0.0f;
  Eigen::Vector3f q = p;
  for (int i = 0; i < octaves; ++i) {
    sum += amplitude * gradient_noise(q, seed + 7919u * static_cast<std::uint32_t>(i));
    norm += amplitude;
    amplitude *= 0.5f;
    q *= 2.0f;
  }
  return sum / norm;
}

}  // namespace ttool::render
