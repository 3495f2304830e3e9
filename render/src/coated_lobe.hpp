#pragma once
#include <optional>

#include "ttool/render/bsdf.hpp"
#include "ttool/render/microfacet.hpp"

namespace ttool::render {

// A dielectric GGX coat over a Lambertian base (Principled-style specular + roughness inputs).
// The base is weighted by the light that crosses the coat twice,
// (1 − F(cos_o)) (1 − F(cos_i)) / (1 − F_avg), so a white base under a smooth coat reflects
// what the coat lets through (Ashikhmin & Shirley 2000 style coupling, without the internal
// reflections that real layers add).
class CoatedLobe {
 public:
  CoatedLobe(float specular, float roughness);

  Rgb eval(const Rgb& albedo, const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const;
  float pdf(const Rgb& albedo, const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const;
  std::optional<BsdfSample> sample(const Rgb& albedo, const Eigen::Vector3f& wo, const Eigen::Vector3f& u) const;

 private:
  float specular_probability(const Rgb& albedo, float cos_o) const;

  bool has_coat_;
  float eta_;
  float fresnel_average_;  // 2 ∫ F(mu) mu dmu over the hemisphere
  AnisotropicGgx ggx_;
};

}  // namespace ttool::render
