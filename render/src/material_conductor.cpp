#include <algorithm>
#include <cmath>

#include "conductor_lobe.hpp"
#include "materials.hpp"

namespace ttool::render {
namespace {

float principled_aspect(float anisotropic) { return std::sqrt(1.0f - 0.9f * std::clamp(anisotropic, 0.0f, 1.0f)); }

Conductor with_roughness(Conductor c, float roughness, float anisotropic) {
  c.roughness = roughness;
  c.anisotropic = anisotropic;
  return c;
}

class ConductorBsdf final : public Bsdf {
 public:
  explicit ConductorBsdf(const Conductor& desc) : lobe_(desc) {}

  Rgb eval(const SurfaceProperties&, const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const override {
    return lobe_.eval(wo, wi);
  }
  float pdf(const SurfaceProperties&, const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const override {
    return lobe_.pdf(wo, wi);
  }
  std::optional<BsdfSample> sample(const SurfaceProperties&, const Eigen::Vector3f& wo,
                                   const Eigen::Vector3f& u) const override {
    return lobe_.sample(wo, u.x(), u.y());
  }

 private:
  ConductorLobe lobe_;
};

}  // namespace

float Conductor::alpha_across_brush() const {
  const float alpha = roughness * roughness;
  return alpha / principled_aspect(anisotropic);
}

float Conductor::alpha_along_brush() const {
  const float alpha = roughness * roughness;
  return alpha * principled_aspect(anisotropic);
}

// RGB optical constants at 650 / 550 / 450 nm. Iron and aluminium: refractiveindex.info (3D
// artists' selection), as tabulated by C. Hindefjord, "RGB IOR values for common metals".
// Chromium: the Lorentz–Drude model of Rakić et al., Appl. Opt. 37, 5271 (1998), evaluated at
// the same wavelengths (docs/renderer.md).
Conductor Conductor::steel(float roughness, float anisotropic) {
  return with_roughness(Conductor{{2.9114f, 2.9497f, 2.5845f}, {3.0893f, 2.9318f, 2.7670f}}, roughness, anisotropic);
}

Conductor Conductor::chrome(float roughness, float anisotropic) {
  return with_roughness(Conductor{{3.5348f, 2.9007f, 2.1448f}, {4.3476f, 4.2311f, 3.8623f}}, roughness, anisotropic);
}

Conductor Conductor::aluminium(float roughness, float anisotropic) {
  return with_roughness(Conductor{{1.3456f, 0.96521f, 0.61722f}, {7.4746f, 6.3995f, 5.3031f}}, roughness, anisotropic);
}

std::unique_ptr<Bsdf> make_conductor_bsdf(const Conductor& desc) { return std::make_unique<ConductorBsdf>(desc); }

}  // namespace ttool::render
