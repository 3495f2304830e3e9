#pragma once
// Microfacet and Fresnel terms, all in the local shading frame: x along the brush (anisotropy
// tangent), y across it, z the shading normal.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "ttool/render/color.hpp"

namespace ttool::render {

inline constexpr float kPi = 3.14159265358979323846f;

// Roughness below this is clamped: a near-delta lobe overflows float in D() and its VNDF pdf.
inline constexpr float kMinAlpha = 1e-3f;

// Anisotropic GGX / Trowbridge–Reitz with Smith height-correlated masking–shadowing
// (Heitz 2014, "Understanding the Masking-Shadowing Function"), sampled through the distribution
// of visible normals (Heitz 2018, "Sampling the GGX Distribution of Visible Normals", JCGT 7(4)).
struct AnisotropicGgx {
  float alpha_x;  // along the brush (local x)
  float alpha_y;  // across the brush (local y)

  AnisotropicGgx(float ax, float ay) : alpha_x(std::max(ax, kMinAlpha)), alpha_y(std::max(ay, kMinAlpha)) {}

  // Normal distribution D(m), per unit solid angle of m, normalised so ∫ D(m) m.z dm = 1.
  float D(const Eigen::Vector3f& m) const {
    if (m.z() <= 0.0f) return 0.0f;
    const float ex = m.x() / alpha_x;
    const float ey = m.y() / alpha_y;
    const float s = ex * ex + ey * ey + m.z() * m.z();
    return 1.0f / (kPi * alpha_x * alpha_y * s * s);
  }

  // Smith's Λ for direction w.
  float lambda(const Eigen::Vector3f& w) const {
    const float z2 = w.z() * w.z();
    if (z2 <= 0.0f) return 1e30f;
    const float ax = alpha_x * w.x();
    const float ay = alpha_y * w.y();
    return 0.5f * (std::sqrt(1.0f + (ax * ax + ay * ay) / z2) - 1.0f);
  }

  float G1(const Eigen::Vector3f& w) const { return 1.0f / (1.0f + lambda(w)); }
  float G2(const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const {
    return 1.0f / (1.0f + lambda(wo) + lambda(wi));
  }

  // A visible normal for the view direction `wo` (wo.z > 0), from two uniform numbers.
  Eigen::Vector3f sample_visible_normal(const Eigen::Vector3f& wo, float u1, float u2) const {
    const Eigen::Vector3f vh = Eigen::Vector3f(alpha_x * wo.x(), alpha_y * wo.y(), wo.z()).normalized();
    const float lensq = vh.x() * vh.x() + vh.y() * vh.y();
    const Eigen::Vector3f t1 =
        lensq > 0.0f ? Eigen::Vector3f(-vh.y(), vh.x(), 0.0f) / std::sqrt(lensq) : Eigen::Vector3f(1.0f, 0.0f, 0.0f);
    const Eigen::Vector3f t2 = vh.cross(t1);
    const float r = std::sqrt(u1);
    const float phi = 2.0f * kPi * u2;
    const float p1 = r * std::cos(phi);
    float p2 = r * std::sin(phi);
    const float s = 0.5f * (1.0f + vh.z());
    p2 = (1.0f - s) * std::sqrt(std::max(0.0f, 1.0f - p1 * p1)) + s * p2;
    const Eigen::Vector3f nh = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0f, 1.0f - p1 * p1 - p2 * p2)) * vh;
    return Eigen::Vector3f(alpha_x * nh.x(), alpha_y * nh.y(), std::max(1e-7f, nh.z())).normalized();
  }

  // Density of the reflected direction wi = reflect(wo, m) when m is drawn by
  // sample_visible_normal: D_wo(m) / (4 wo·m) = G1(wo) D(m) / (4 wo.z).
  float reflection_pdf(const Eigen::Vector3f& wo, const Eigen::Vector3f& m) const {
    if (wo.z() <= 0.0f) return 0.0f;
    return G1(wo) * D(m) / (4.0f * wo.z());
  }
};

inline Eigen::Vector3f reflect(const Eigen::Vector3f& w, const Eigen::Vector3f& m) { return 2.0f * w.dot(m) * m - w; }

// Unpolarised Fresnel reflectance of a conductor with complex index eta + i k seen from air,
// for one wavelength: the exact formula, not Schlick's approximation. It is written in real
// arithmetic (with a^2 + b^2 = |n^2 - sin^2|, a = Re sqrt(n^2 - sin^2)) because std::complex
// division carries C99 NaN/infinity checks that cost a path tracer a few percent; the result
// equals the complex form to float rounding (test_materials.cpp).
inline float fresnel_conductor(float cos_i, float eta, float k) {
  cos_i = std::clamp(cos_i, 0.0f, 1.0f);
  const float cos2 = cos_i * cos_i;
  const float sin2 = 1.0f - cos2;
  const float eta2 = eta * eta;
  const float k2 = k * k;
  const float t0 = eta2 - k2 - sin2;
  const float a2_plus_b2 = std::sqrt(t0 * t0 + 4.0f * eta2 * k2);
  // a = Re sqrt(n^2 - sin^2), b its imaginary part, a b = eta k. When t0 < 0 (a strong absorber)
  // a^2 = (|.| + t0) / 2 cancels, so a comes from b instead.
  float a;
  if (t0 >= 0.0f) {
    a = std::sqrt(0.5f * (a2_plus_b2 + t0));
  } else {
    const float b = std::sqrt(0.5f * (a2_plus_b2 - t0));
    a = b > 0.0f ? eta * k / b : 0.0f;
  }
  const float t1 = a2_plus_b2 + cos2;
  const float t2 = 2.0f * cos_i * a;
  const float r_perpendicular = (t1 - t2) / (t1 + t2);
  const float t3 = cos2 * a2_plus_b2 + sin2 * sin2;
  const float t4 = t2 * sin2;
  const float r_parallel = r_perpendicular * (t3 - t4) / (t3 + t4);
  return 0.5f * (r_parallel + r_perpendicular);
}

inline Rgb fresnel_conductor(float cos_i, const Rgb& eta, const Rgb& k) {
  return {fresnel_conductor(cos_i, eta[0], k[0]), fresnel_conductor(cos_i, eta[1], k[1]),
          fresnel_conductor(cos_i, eta[2], k[2])};
}

// Unpolarised Fresnel reflectance of a dielectric of relative index eta, light arriving from
// the outside (air) side.
inline float fresnel_dielectric(float cos_i, float eta) {
  cos_i = std::clamp(cos_i, 0.0f, 1.0f);
  const float sin2_t = (1.0f - cos_i * cos_i) / (eta * eta);
  if (sin2_t >= 1.0f) return 1.0f;
  const float cos_t = std::sqrt(1.0f - sin2_t);
  const float r_parallel = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  const float r_perpendicular = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
  return 0.5f * (r_parallel * r_parallel + r_perpendicular * r_perpendicular);
}

// Blender's Principled "Specular" input sets the normal-incidence reflectance F0 = 0.08 specular;
// this is the index of refraction that gives that F0.
inline float ior_from_principled_specular(float specular) {
  const float s = std::sqrt(std::clamp(0.08f * specular, 0.0f, 0.99f));
  return (1.0f + s) / (1.0f - s);
}

// Cosine-weighted hemisphere direction (Malley's method) and its density cos/π.
inline Eigen::Vector3f sample_cosine_hemisphere(float u1, float u2) {
  const float r = std::sqrt(u1);
  const float phi = 2.0f * kPi * u2;
  return {r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0f, 1.0f - u1))};
}

}  // namespace ttool::render
