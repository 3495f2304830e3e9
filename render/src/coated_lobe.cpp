#include "coated_lobe.hpp"

#include <algorithm>

namespace ttool::render {
namespace {

float hemispherical_fresnel_average(float eta) {
  constexpr int kSteps = 256;
  double sum = 0.0;
  for (int i = 0; i < kSteps; ++i) {
    const float mu = (static_cast<float>(i) + 0.5f) / kSteps;
    sum += 2.0 * fresnel_dielectric(mu, eta) * mu / kSteps;
  }
  return static_cast<float>(sum);
}

}  // namespace

CoatedLobe::CoatedLobe(float specular, float roughness)
    : has_coat_(specular > 0.0f),
      eta_(ior_from_principled_specular(specular)),
      fresnel_average_(has_coat_ ? hemispherical_fresnel_average(eta_) : 0.0f),
      ggx_(roughness * roughness, roughness * roughness) {}

float CoatedLobe::specular_probability(const Rgb& albedo, float cos_o) const {
  if (!has_coat_) return 0.0f;
  const float f = fresnel_dielectric(cos_o, eta_);
  const float diffuse = (1.0f - f) * std::max(luminance(albedo), 0.02f);
  return std::clamp(f / (f + diffuse), 0.1f, 0.9f);
}

Rgb CoatedLobe::eval(const Rgb& albedo, const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const {
  if (wo.z() <= 0.0f || wi.z() <= 0.0f) return Rgb::Zero();
  if (!has_coat_) return albedo * (wi.z() / kPi);
  const float transmitted =
      (1.0f - fresnel_dielectric(wo.z(), eta_)) * (1.0f - fresnel_dielectric(wi.z(), eta_)) / (1.0f - fresnel_average_);
  const Eigen::Vector3f m = (wo + wi).normalized();
  const float coat = fresnel_dielectric(wo.dot(m), eta_) * ggx_.D(m) * ggx_.G2(wo, wi) / (4.0f * wo.z());
  return albedo * (transmitted * wi.z() / kPi) + coat;
}

float CoatedLobe::pdf(const Rgb& albedo, const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const {
  if (wo.z() <= 0.0f || wi.z() <= 0.0f) return 0.0f;
  const float p_coat = specular_probability(albedo, wo.z());
  const float diffuse_pdf = wi.z() / kPi;
  if (p_coat == 0.0f) return diffuse_pdf;
  return p_coat * ggx_.reflection_pdf(wo, (wo + wi).normalized()) + (1.0f - p_coat) * diffuse_pdf;
}

std::optional<BsdfSample> CoatedLobe::sample(const Rgb& albedo, const Eigen::Vector3f& wo,
                                             const Eigen::Vector3f& u) const {
  if (wo.z() <= 0.0f) return std::nullopt;
  const float p_coat = specular_probability(albedo, wo.z());
  Eigen::Vector3f wi;
  if (u.z() < p_coat) {
    wi = reflect(wo, ggx_.sample_visible_normal(wo, u.x(), u.y()));
  } else {
    wi = sample_cosine_hemisphere(u.x(), u.y());
  }
  if (wi.z() <= 0.0f) return std::nullopt;
  const float density = pdf(albedo, wo, wi);
  if (!(density > 0.0f)) return std::nullopt;
  return BsdfSample{wi, eval(albedo, wo, wi) / density, density};
}

}  // namespace ttool::render
