#include <algorithm>
#include <vector>

#include "coated_lobe.hpp"
#include "conductor_lobe.hpp"
#include "materials.hpp"
#include "noise.hpp"
#include "ttool/core/error.hpp"
#include "ttool/render/sample_stream.hpp"

namespace ttool::render {
namespace {

// The noise level below which the paint is worn through, chosen as the `wear` quantile of the
// noise over a fixed set of points, so that `wear` is close to the exposed area fraction.
float wear_threshold(float wear, std::uint32_t seed) {
  if (wear <= 0.0f) return -1e30f;
  if (wear >= 1.0f) return 1e30f;
  constexpr int kProbes = 4096;
  std::vector<float> values;
  values.reserve(kProbes);
  SampleStream stream(seed, 0x57EA5ull, 0);
  for (int i = 0; i < kProbes; ++i) {
    const Eigen::Vector3f p = 64.0f * stream.next3();
    values.push_back(fractal_noise(p, 4, seed));
  }
  const auto rank = static_cast<std::size_t>(wear * (kProbes - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(rank), values.end());
  return values[rank];
}

class PaintedMetalBsdf final : public Bsdf {
 public:
  explicit PaintedMetalBsdf(const PaintedMetal& desc)
      : paint_colour_(desc.paint),
        paint_(desc.specular, desc.roughness),
        metal_(desc.bare_metal),
        inverse_scale_(1.0f / desc.wear_scale_mm),
        seed_(desc.wear_seed),
        threshold_(wear_threshold(desc.wear, desc.wear_seed)) {
    if (!(desc.wear_scale_mm > 0.0f)) {
      throw Error("PaintedMetal.wear_scale_mm must be positive; set it to the size of the worn patches in mm.");
    }
  }

  SurfaceProperties at(const SurfacePoint& point) const override {
    SurfaceProperties props;
    props.albedo = paint_colour_;
    props.bare_metal =
        threshold_ > -1e29f && fractal_noise(point.position_model * inverse_scale_, 4, seed_) < threshold_;
    return props;
  }

  Rgb eval(const SurfaceProperties& props, const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const override {
    return props.bare_metal ? metal_.eval(wo, wi) : paint_.eval(props.albedo, wo, wi);
  }
  float pdf(const SurfaceProperties& props, const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const override {
    return props.bare_metal ? metal_.pdf(wo, wi) : paint_.pdf(props.albedo, wo, wi);
  }
  std::optional<BsdfSample> sample(const SurfaceProperties& props, const Eigen::Vector3f& wo,
                                   const Eigen::Vector3f& u) const override {
    return props.bare_metal ? metal_.sample(wo, u.x(), u.y()) : paint_.sample(props.albedo, wo, u);
  }

 private:
  Rgb paint_colour_;
  CoatedLobe paint_;
  ConductorLobe metal_;
  float inverse_scale_;
  std::uint32_t seed_;
  float threshold_;
};

}  // namespace

std::unique_ptr<Bsdf> make_painted_metal_bsdf(const PaintedMetal& desc) {
  return std::make_unique<PaintedMetalBsdf>(desc);
}

}  // namespace ttool::render
