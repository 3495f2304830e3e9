#pragma once
#include <optional>

#include "ttool/render/bsdf.hpp"
#include "ttool/render/microfacet.hpp"

namespace ttool::render {

// Single-scattering rough conductor: f = F(wo·m) D(m) G2(wo, wi) / (4 cos_o cos_i).
class ConductorLobe {
 public:
  explicit ConductorLobe(const Conductor& desc)
      : eta_(desc.eta), k_(desc.k), ggx_(desc.alpha_along_brush(), desc.alpha_across_brush()) {}

  Rgb eval(const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const {
    if (wo.z() <= 0.0f || wi.z() <= 0.0f) return Rgb::Zero();
    const Eigen::Vector3f m = (wo + wi).normalized();
    const float value = ggx_.D(m) * ggx_.G2(wo, wi) / (4.0f * wo.z());
    return fresnel_conductor(wo.dot(m), eta_, k_) * value;
  }

  float pdf(const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const {
    if (wo.z() <= 0.0f || wi.z() <= 0.0f) return 0.0f;
    return ggx_.reflection_pdf(wo, (wo + wi).normalized());
  }

  std::optional<BsdfSample> sample(const Eigen::Vector3f& wo, float u1, float u2) const {
    if (wo.z() <= 0.0f) return std::nullopt;
    const Eigen::Vector3f m = ggx_.sample_visible_normal(wo, u1, u2);
    const Eigen::Vector3f wi = reflect(wo, m);
    if (wi.z() <= 0.0f) return std::nullopt;
    const float pdf = ggx_.reflection_pdf(wo, m);
    if (!(pdf > 0.0f)) return std::nullopt;
    // With visible-normal sampling f·cos/pdf reduces to F · G2 / G1(wo).
    const Rgb weight = fresnel_conductor(wo.dot(m), eta_, k_) * (ggx_.G2(wo, wi) / ggx_.G1(wo));
    return BsdfSample{wi, weight, pdf};
  }

 private:
  Rgb eta_;
  Rgb k_;
  AnisotropicGgx ggx_;
};

}  // namespace ttool::render
