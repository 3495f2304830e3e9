#pragma once
// Monte-Carlo directional albedo estimators shared by the BSDF tests.
#include <cmath>

#include "ttool/render/bsdf.hpp"
#include "ttool/render/microfacet.hpp"
#include "ttool/render/sample_stream.hpp"

namespace ttool::render::test {

struct Estimate {
  double mean = 0.0;
  double standard_error = 0.0;
};

class Accumulator {
 public:
  void add(double x) {
    ++n_;
    sum_ += x;
    sum_sq_ += x * x;
  }
  Estimate result() const {
    const double mean = sum_ / n_;
    const double var = std::max(0.0, sum_sq_ / n_ - mean * mean);
    return {mean, std::sqrt(var / n_)};
  }

 private:
  long n_ = 0;
  double sum_ = 0.0;
  double sum_sq_ = 0.0;
};

inline Eigen::Vector3f direction_at(double theta_deg, double phi_deg) {
  const double t = theta_deg * M_PI / 180.0;
  const double p = phi_deg * M_PI / 180.0;
  return Eigen::Vector3d(std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)).cast<float>();
}

// Green-channel albedo ∫ f cos dωi estimated with the BSDF's own importance sampling.
inline Estimate sampled_albedo(const Bsdf& bsdf, const SurfaceProperties& props, const Eigen::Vector3f& wo, int n,
                               std::uint64_t seed) {
  Accumulator acc;
  for (int i = 0; i < n; ++i) {
    SampleStream rng(seed, 1, static_cast<std::uint64_t>(i));
    const auto s = bsdf.sample(props, wo, rng.next3());
    acc.add(s ? s->weight[1] : 0.0);
  }
  return acc.result();
}

// The same integral with directions drawn uniformly over the hemisphere (independent of the
// BSDF's sampler and pdf).
inline Estimate uniform_albedo(const Bsdf& bsdf, const SurfaceProperties& props, const Eigen::Vector3f& wo, int n,
                               std::uint64_t seed) {
  Accumulator acc;
  for (int i = 0; i < n; ++i) {
    SampleStream rng(seed, 2, static_cast<std::uint64_t>(i));
    const float z = rng.next();
    const float phi = 2.0f * kPi * rng.next();
    const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    const Eigen::Vector3f wi(r * std::cos(phi), r * std::sin(phi), z);
    acc.add(bsdf.eval(props, wo, wi)[1] * 2.0 * M_PI);
  }
  return acc.result();
}

}  // namespace ttool::render::test
