#pragma once
// Distant lighting from an equirectangular radiance map.
//
// Directions are mapped as Blender Cycles maps its Environment Texture, in the environment frame
// (+z zenith): u = 0.5 − atan2(y, x) / 2π across the image, and the polar angle θ = acos(z) =
// π v with v = 0 at the image's top row. The image centre therefore looks along +x, and u = 0.25
// along +y. `world_from_env` turns that frame into the scene's world frame.
#include <Eigen/Core>
#include <cstdint>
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

  const Image& image() const { return *image_; }
  // The weights the sampling density is proportional to (width × height, row-major).
  const std::vector<float>& sampling_weights() const { return weights_; }

 private:
  // Everything sampling and lookups need about one map pixel, together in one cache line.
  struct Texel {
    float cdf_end;  // the row's conditional cdf at the pixel's right edge
    float density;  // the pixel's conditional density within its row (× width)
    Rgb radiance;   // intensity already applied
    int guide;      // the pixel holding u = x / width in the row's cdf
  };
  const Texel& texel(int x, int y) const { return texels_.get()[static_cast<std::size_t>(y) * image_->width + x]; }
  Eigen::Vector2i pixel_of(const Eigen::Vector2f& uv) const;
  int sample_column(int row, float u) const;

  std::shared_ptr<const Image> image_;
  Eigen::Matrix3f world_from_env_;
  Eigen::Matrix3f env_from_world_;
  float intensity_;
  std::vector<float> weights_;
  struct FreeDeleter {
    void operator()(Texel* p) const;
  };
  std::unique_ptr<Texel[], FreeDeleter> texels_;
  Distribution1D rows_;  // marginal over rows
};

// A procedural workshop interior for scenes without an HDR map: concrete floor, walls with
// daylight windows, a dark ceiling with fluorescent strip lights (bright features that brushed
// metal needs to reflect). Equirectangular, 2:1, as above; layout and brightness follow `seed`.
Image make_workshop_environment(std::uint32_t seed, int width = 512);

}  // namespace ttool::render
