#pragma once
#include <Eigen/Core>
#include <cstdint>

namespace ttool::render {

// A 64-bit finaliser (splitmix64): decorrelates neighbouring counters.
inline std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// The random numbers of one camera sample. They are a function of (image seed, pixel index,
// sample index, dimension) only, so an image is byte-identical whatever the thread count or
// the order pixels are rendered in.
//
// Each call draws the next dimension (1D) or pair of dimensions (2D) of an Owen-scrambled Sobol
// sequence over the pixel's samples ("padded" sampling, Burley 2020, "Practical Hash-based Owen
// Scrambling", JCGT 9(4)): the N samples of a pixel are stratified in every dimension pair (the
// sub-pixel position, each light sample, each BSDF sample) while a per-pixel, per-dimension hash
// scrambles the values and shuffles the sample order, so pairs and pixels stay uncorrelated.
class SampleStream {
 public:
  SampleStream() = default;
  SampleStream(std::uint64_t image_seed, std::uint64_t pixel_index, std::uint64_t sample_index)
      : key_(mix64(image_seed ^ mix64(pixel_index + 0x632BE59BD9B4E019ull))),
        index_(static_cast<std::uint32_t>(sample_index)) {}

  // Uniform on [0, 1).
  float next() {
    const std::uint32_t seed = dimension_seed(0);
    const std::uint32_t i = scramble(index_, seed);
    return to_unit(scramble(reverse_bits(i), seed ^ 0x5BD1E995u));
  }

  Eigen::Vector2f next2() {
    const std::uint32_t seed = dimension_seed(1);
    const std::uint32_t i = scramble(index_, seed);
    return {to_unit(scramble(reverse_bits(i), seed ^ 0x68E31DA4u)),
            to_unit(scramble(sobol_second(i), seed ^ 0xB5297A4Du))};
  }

  Eigen::Vector3f next3() {
    const Eigen::Vector2f a = next2();
    return {a.x(), a.y(), next()};
  }

 private:
  static std::uint32_t reverse_bits(std::uint32_t x) {
    x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
    x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
    x = ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
    x = ((x >> 8) & 0x00FF00FFu) | ((x & 0x00FF00FFu) << 8);
    return (x >> 16) | (x << 16);
  }

  // The second Sobol dimension: direction numbers v_1 = 2^31, v_k = v_{k-1} ^ (v_{k-1} >> 1).
  static std::uint32_t sobol_second(std::uint32_t i) {
    std::uint32_t result = 0;
    for (std::uint32_t v = 1u << 31; i != 0; i >>= 1, v ^= v >> 1) {
      if (i & 1u) result ^= v;
    }
    return result;
  }

  // A hash in which each bit depends only on the bits below it (Laine–Karras style), applied to
  // the reversed bits: a nested uniform (Owen) scramble of a base-2 digit sequence.
  static std::uint32_t scramble(std::uint32_t x, std::uint32_t seed) {
    x = reverse_bits(x);
    x += seed;
    x ^= x * 0x6C50B47Cu;
    x ^= x * 0xB82F1E52u;
    x ^= x * 0xC7AFE638u;
    x ^= x * 0x8D22F6E6u;
    return reverse_bits(x);
  }

  // 24 random bits, so the value is exact in float and never rounds up to 1.
  static float to_unit(std::uint32_t x) { return static_cast<float>(x >> 8) * (1.0f / 16777216.0f); }

  std::uint32_t dimension_seed(std::uint64_t kind) {
    return static_cast<std::uint32_t>(mix64(key_ ^ mix64((dimension_++ << 1) | kind)));
  }

  std::uint64_t key_ = 0;
  std::uint32_t index_ = 0;
  std::uint64_t dimension_ = 0;
};

// The sub-pixel offset of a pixel's sample, in [-0.5, 0.5)²: the first dimension pair of its
// SampleStream (the camera samples of a pixel are stratified over its square).
inline Eigen::Vector2d pixel_jitter(std::uint64_t image_seed, std::uint64_t pixel_index, std::uint64_t sample_index) {
  SampleStream stream(image_seed, pixel_index, sample_index);
  const Eigen::Vector2f u = stream.next2();
  return {static_cast<double>(u.x()) - 0.5, static_cast<double>(u.y()) - 0.5};
}

}  // namespace ttool::render
