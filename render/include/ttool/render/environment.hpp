#pragma once
// Distant lighting from an equirectangular radiance map.
//
// Directions are mapped as Blender Cycles maps its Environment Texture, in the environment frame
// (+z zenith): u = 0.5 − atan2(y, x) / 2π across the image, and the polar angle θ = acos(z) =
// π v with v = 0 at the image's top row. The image centre therefore looks along +x, and u = 0.25
// along +y. `world_from_env` turns that frame into the scene's world frame.
#include <Eigen/Core>
#include <cstdint>
#include <cstddef>
#include <memory>
#include <optional>

#include "ttool/render/distribution.hpp"
#include "ttool/render/image.hpp"

namespace ttool::render {

Eigen::Vector2f equirect_uv_from_direction(const Eigen::Vector3f& d_env);
Eigen::Vector3f equirect_direction_from_uv(const Eigen::Vector2f& uv);

class EnvironmentLight {
 public:
  // `intensity` scales the radiance; the map is importance sampled by luminance · sin θ.
  EnvironmentLight(std::shared_ptr<const Image> image, const Eigen::Matrix3f& world_from_env, float intensity);

  // The radiance that lights the scene: the map's pixels as constant patches of the sphere
  // (what sample() draws from). Used for every direction a surface receives light from.
  Rgb radiance(const Eigen::Vector3f& direction_world) const;
  // The map as the camera sees it directly: bilinearly interpolated, so a magnified background
  // shows no pixel blocks.
  Rgb background(const Eigen::Vector3f& direction_world) const;
  // Density, per unit solid angle, with which sample() returns `direction_world`.
  float pdf(const Eigen::Vector3f& direction_world) const;

  struct Sample {
    Eigen::Vector3f direction;  // world frame, unit, towards the environment
    Rgb radiance;
    float pdf;  // per unit solid angle
  };
  std::optional<Sample> sample(const Eigen::Vector2f& u) const;
  // radiance() and pdf() of one direction, sharing the lookup.
  Sample evaluate(const Eigen::Vector3f& direction_world) const;

  // The lookups are random and miss the cache, so a path tracer can start them early and let
  // a ray's traversal hide the memory latency. Each pair gives exactly what the one-step call
  // gives: sample(begin_sample(u)) == sample(u), evaluate(locate(d)) == evaluate(d).
  struct PendingSample {
    Eigen::Vector2f u;
    Distribution1D::Sample row;
    int block;  // the block of the row's cdf that holds u.x()
  };
  // Does the cached part of sample(u) and prefetches the rest.
  PendingSample begin_sample(const Eigen::Vector2f& u) const;
  std::optional<Sample> sample(const PendingSample& pending) const;
  struct Lookup {
    Eigen::Vector3f direction_world;
    Eigen::Vector3f direction_env;
    std::size_t texel;
  };
  // Finds the pixel `direction_world` falls in and prefetches its record.
  Lookup locate(const Eigen::Vector3f& direction_world) const;
  Sample evaluate(const Lookup& lookup) const;

  const Image& image() const { return *image_; }
  // The weights the sampling density is proportional to (width × height, row-major).
  const std::vector<float>& sampling_weights() const { return weights_; }

 private:
  // What a lookup needs about one map pixel, 16 bytes, so that one cache line holds it.
  struct alignas(16) Texel {
    Rgb radiance;    // intensity already applied
    float pdf_area;  // density per unit area of the (u, v) square: row density × column density
  };
  static_assert(sizeof(Texel) == 16, "one Texel must stay 16 bytes");
  // Every row's conditional cdf is searched in two steps: first its value at the end of each
  // block of kBlock pixels (a small table that stays in cache), then one block of the full cdf
  // (one cache line). The result is exactly the first pixel whose cdf exceeds u.
  static constexpr int kBlock = 16;
  std::size_t texel_index(const Eigen::Vector3f& d_env) const;
  int row_block(int row, float u) const;

  std::shared_ptr<const Image> image_;
  Eigen::Matrix3f world_from_env_;
  Eigen::Matrix3f env_from_world_;
  float intensity_;
  std::vector<float> weights_;
  struct FreeDeleter {
    void operator()(void* p) const;
  };
  // One block (on 2 MB pages where the kernel allows: lookups land anywhere in the map) holding
  // the Texels, then every pixel's cdf value at its right edge, then the per-block cdf ends.
  std::unique_ptr<void, FreeDeleter> memory_;
  const Texel* texels_ = nullptr;
  const float* cdf_end_ = nullptr;    // width × height, row-major
  const float* block_end_ = nullptr;  // blocks_per_row_ × height
  int blocks_per_row_ = 0;
  Distribution1D rows_;  // marginal over rows
};

// A procedural workshop interior for scenes without an HDR map: concrete floor, walls with
// daylight windows, a dark ceiling with fluorescent strip lights (bright features that brushed
// metal needs to reflect). Equirectangular, 2:1, as above; layout and brightness follow `seed`.
Image make_workshop_environment(std::uint32_t seed, int width = 512);

}  // namespace ttool::render
