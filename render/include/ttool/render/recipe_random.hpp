#pragma once
// Random numbers for scene recipes. Every draw is a function of a 64-bit seed and a counter
// only (splitmix64; Box–Muller for normals), so a recipe image depends on (recipe seed, image
// index) and never on the thread or the order images are rendered in.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <string_view>

#include "ttool/render/sample_stream.hpp"

namespace ttool::render {

// A closed interval a value is drawn from uniformly (min == max: a constant).
struct Range {
  double min = 0.0;
  double max = 0.0;
};

// The seed of image `index` of a recipe run with `recipe_seed`.
inline std::uint64_t recipe_image_seed(std::uint64_t recipe_seed, std::uint64_t index) {
  return mix64(mix64(recipe_seed ^ 0x1D8E4E27C47D124Full) + index);
}
// The seed of everything a whole scene (a capture, a sequence) shares.
inline std::uint64_t recipe_scene_seed(std::uint64_t recipe_seed, std::uint64_t scene_id) {
  return mix64(mix64(recipe_seed ^ 0x5CE7E5EEDA11C0DEull) + scene_id);
}

class RecipeRandom {
 public:
  // `purpose` separates independent streams of one seed (lighting, props, augmentation), so
  // changing how many numbers one aspect draws never shifts another.
  explicit RecipeRandom(std::uint64_t seed, std::string_view purpose = {}) : state_(mix64(seed ^ hash(purpose))) {}

  std::uint64_t next_u64() { return mix64(state_ += 0x9E3779B97F4A7C15ull); }
  // Uniform on [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  double uniform(const Range& r) { return uniform(r.min, r.max); }
  // exp(uniform(log a, log b)): for scales such as light intensity; a, b > 0.
  double log_uniform(const Range& r) { return std::exp(uniform(std::log(r.min), std::log(r.max))); }
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  bool chance(double p) { return uniform() < p; }
  int index(int n) { return static_cast<int>(uniform() * n) % n; }
  Eigen::Vector3d normal3() { return {normal(), normal(), normal()}; }

 private:
  static std::uint64_t hash(std::string_view text) {
    std::uint64_t h = 0xCBF29CE484222325ull;  // FNV-1a
    for (const char c : text) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001B3ull;
    return h;
  }
  std::uint64_t state_;
};

}  // namespace ttool::render
