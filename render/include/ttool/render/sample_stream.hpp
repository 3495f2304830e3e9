#pragma once
#include <Eigen/Core>
#include <cstdint>

namespace ttool::render {

// A 64-bit finaliser (splitmix64): decorrelates neighbouring counters.
constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

namespace sample_stream_detail {

constexpr std::uint32_t reverse_bits(std::uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
  x = ((x >> 8) & 0x00FF00FFu) | ((x & 0x00FF00FFu) << 8);
  return (x >> 16) | (x << 16);
}

// The second Sobol dimension is linear over GF(2) in the bits of the index (direction numbers
// v_0 = 2^31, v_k = v_{k-1} ^ (v_{k-1} >> 1)). Composed with bit reversal on both sides it is
// still linear, so it is one table lookup per byte: byte b of the input, value of the output.
struct ReversedSobolTables {
  std::uint32_t entry[4][256];
};
constexpr ReversedSobolTables make_reversed_sobol_tables() {
  std::uint32_t column[32] = {};  // output for input bit j: reverse(v_{31 - j})
  std::uint32_t v[32] = {};
  v[0] = 1u << 31;
  for (int k = 1; k < 32; ++k) v[k] = v[k - 1] ^ (v[k - 1] >> 1);
  for (int j = 0; j < 32; ++j) column[j] = reverse_bits(v[31 - j]);
  ReversedSobolTables t{};
  for (int b = 0; b < 4; ++b) {
    for (int byte = 0; byte < 256; ++byte) {
      std::uint32_t value = 0;
      for (int bit = 0; bit < 8; ++bit) {
        if (byte & (1 << bit)) value ^= column[8 * b + bit];
      }
      t.entry[b][byte] = value;
    }
  }
  return t;
}
inline constexpr ReversedSobolTables kReversedSobol = make_reversed_sobol_tables();

// mix64((dimension << 1) | kind) of the first dimensions, which every stream asks for.
constexpr int kTabulatedDimensions = 64;
struct DimensionHashes {
  std::uint64_t entry[2 * kTabulatedDimensions];
};
constexpr DimensionHashes make_dimension_hashes() {
  DimensionHashes t{};
  for (int i = 0; i < 2 * kTabulatedDimensions; ++i) t.entry[i] = mix64(static_cast<std::uint64_t>(i));
  return t;
}
inline constexpr DimensionHashes kDimensionHashes = make_dimension_hashes();

}  // namespace sample_stream_detail

// The random numbers of one camera sample. They are a function of (image seed, pixel index,
// sample index, dimension) only, so an image is byte-identical whatever the thread count or
// the order pixels are rendered in.
//
// Each call draws the next dimension (1D) or pair of dimensions (2D) of an Owen-scrambled Sobol
// sequence over the pixel's samples ("padded" sampling, Burley 2020, "Practical Hash-based Owen
// Scrambling", JCGT 9(4)): the N samples of a pixel are stratified in every dimension pair (the
// sub-pixel position, each light sample, each BSDF sample) while a per-pixel, per-dimension hash
// scrambles the values and shuffles the sample order, so pairs and pixels stay uncorrelated.
//
// In terms of scramble(x, s) = reverse(hash(reverse(x), s)) (an Owen scramble of x's digits):
// the shuffled index is i = scramble(index, s), the first value scramble(reverse(i), s'), the
// second scramble(sobol_second(i), s''). The code below computes exactly these with the
// bit reversals that cancel left out, the index reversed once, and the second Sobol dimension
// (with its reversals) from tables.
class SampleStream {
 public:
  SampleStream() = default;
  SampleStream(std::uint64_t image_seed, std::uint64_t pixel_index, std::uint64_t sample_index)
      : key_(mix64(image_seed ^ mix64(pixel_index + 0x632BE59BD9B4E019ull))),
        reversed_index_(sample_stream_detail::reverse_bits(static_cast<std::uint32_t>(sample_index))) {}

  // Uniform on [0, 1).
  float next() {
    const std::uint32_t seed = dimension_seed(0);
    const std::uint32_t i = sample_stream_detail::reverse_bits(hash(reversed_index_, seed));
    return to_unit(sample_stream_detail::reverse_bits(hash(i, seed ^ 0x5BD1E995u)));
  }

  Eigen::Vector2f next2() {
    const std::uint32_t seed = dimension_seed(1);
    const std::uint32_t reversed_i = hash(reversed_index_, seed);
    const std::uint32_t i = sample_stream_detail::reverse_bits(reversed_i);
    return {to_unit(sample_stream_detail::reverse_bits(hash(i, seed ^ 0x68E31DA4u))),
            to_unit(sample_stream_detail::reverse_bits(hash(reversed_sobol_second(reversed_i), seed ^ 0xB5297A4Du)))};
  }

  Eigen::Vector3f next3() {
    const Eigen::Vector2f a = next2();
    return {a.x(), a.y(), next()};
  }

  // Every next() and next2() is one draw (next3() two); skip(n) moves past n draws, as making
  // them would, without computing them.
  static constexpr std::uint64_t kDrawsPerTriple = 2;
  void skip(std::uint64_t draws) { dimension_ += draws; }

 private:
  // reverse(sobol_second(reverse(x))).
  static std::uint32_t reversed_sobol_second(std::uint32_t x) {
    const auto& t = sample_stream_detail::kReversedSobol.entry;
    return t[0][x & 0xFFu] ^ t[1][(x >> 8) & 0xFFu] ^ t[2][(x >> 16) & 0xFFu] ^ t[3][x >> 24];
  }

  // A hash in which each bit depends only on the bits below it (Laine–Karras style); on
  // reversed bits it is a nested uniform (Owen) scramble of a base-2 digit sequence.
  static std::uint32_t hash(std::uint32_t x, std::uint32_t seed) {
    x += seed;
    x ^= x * 0x6C50B47Cu;
    x ^= x * 0xB82F1E52u;
    x ^= x * 0xC7AFE638u;
    x ^= x * 0x8D22F6E6u;
    return x;
  }

  // 24 random bits, so the value is exact in float and never rounds up to 1.
  static float to_unit(std::uint32_t x) { return static_cast<float>(x >> 8) * (1.0f / 16777216.0f); }

  std::uint32_t dimension_seed(std::uint64_t kind) {
    const std::uint64_t d = (dimension_++ << 1) | kind;
    const std::uint64_t h = d < 2 * sample_stream_detail::kTabulatedDimensions
                                ? sample_stream_detail::kDimensionHashes.entry[d]
                                : mix64(d);
    return static_cast<std::uint32_t>(mix64(key_ ^ h));
  }

  std::uint64_t key_ = 0;
  std::uint32_t reversed_index_ = 0;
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
