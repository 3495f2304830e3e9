#pragma once
#include <Eigen/Core>
#include <cstdint>

namespace ttool::render {

// Perlin-style gradient noise on the integer lattice, in about [-1, 1], with gradients hashed
// from the lattice point and `seed`: a pure function of its arguments.
float gradient_noise(const Eigen::Vector3f& p, std::uint32_t seed);

// Fractal sum of `octaves` noise layers, each at twice the frequency and half the amplitude.
float fractal_noise(const Eigen::Vector3f& p, int octaves, std::uint32_t seed);

}  // namespace ttool::render
