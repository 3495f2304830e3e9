#include "wood_grain.hpp"

#include <algorithm>
#include <cmath>

#include "noise.hpp"
#include "ttool/core/error.hpp"

namespace ttool::render {
namespace {

float smoothstep(float a, float b, float x) {
  const float t = std::clamp((x - a) / (b - a), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

}  // namespace

WoodPattern::WoodPattern(const WoodGrain& grain) : grain_(grain) {
  if (!(grain.ring_spacing_mm > 0.0f) || grain.grain_direction.norm() < 1e-9) {
    throw Error("WoodGrain needs ring_spacing_mm > 0 and a non-zero grain_direction; set both in the material.");
  }
  pith_ = grain.pith_point_mm.cast<float>();
  along_ = grain.grain_direction.normalized().cast<float>();
  const Eigen::Vector3f helper = std::abs(along_.z()) < 0.9f ? Eigen::Vector3f::UnitZ() : Eigen::Vector3f::UnitX();
  across_1_ = along_.cross(helper).normalized();
  across_2_ = along_.cross(across_1_);
}

Rgb WoodPattern::colour(const Eigen::Vector3f& p_model) const {
  const Eigen::Vector3f d = p_model - pith_;
  const float s = d.dot(along_);
  const float x = d.dot(across_1_);
  const float y = d.dot(across_2_);
  const float spacing = grain_.ring_spacing_mm;
  // Rings wobble slowly along the trunk and a little faster around it.
  const Eigen::Vector3f warp_point(s / (40.0f * spacing), x / (6.0f * spacing), y / (6.0f * spacing));
  const float radius =
      std::sqrt(x * x + y * y) + grain_.ring_distortion * spacing * fractal_noise(warp_point, 3, grain_.seed);
  const float phase = radius / spacing;
  const float t = phase - std::floor(phase);
  // Earlywood is light at the start of a ring; latewood darkens towards its end, then the next
  // ring starts abruptly.
  const float late = smoothstep(0.45f, 0.85f, t);
  Rgb c = (1.0f - late) * grain_.earlywood + late * grain_.latewood;
  const Eigen::Vector3f fibre_point(s / (3.0f * spacing), x * 2.5f / spacing, y * 2.5f / spacing);
  const float streak = fractal_noise(fibre_point, 2, grain_.seed + 101u);
  const float ring_tint = 0.08f * gradient_noise(Eigen::Vector3f(phase * 0.7f, 0.5f, 0.5f), grain_.seed + 202u);
  c *= std::max(0.0f, 1.0f + grain_.streak_strength * 2.0f * streak + ring_tint);
  return c.max(0.0f).min(1.0f);
}

}  // namespace ttool::render
