#include "ttool/render/distribution.hpp"

#include <algorithm>
#include <cmath>

#include "ttool/core/error.hpp"

namespace ttool::render {
namespace {

int bin_of(float x, int n) { return std::clamp(static_cast<int>(x * static_cast<float>(n)), 0, n - 1); }

}  // namespace

Distribution1D::Distribution1D(std::vector<float> weights) {
  if (weights.empty()) throw Error("Distribution1D needs at least one weight; pass a non-empty list.");
  const std::size_t n = weights.size();
  std::vector<double> cdf(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const float w = std::isfinite(weights[i]) ? std::max(weights[i], 0.0f) : 0.0f;
    cdf[i + 1] = cdf[i] + w;
  }
  const double total = cdf[n];
  integral_ = total / static_cast<double>(n);
  // All zero: uniform, so that sampling stays defined (the integral still reports 0).
  for (std::size_t i = 0; i <= n; ++i) {
    cdf[i] = total > 0.0 ? cdf[i] / total : static_cast<double>(i) / static_cast<double>(n);
  }
  cdf[n] = 1.0;
  cdf_.assign(cdf.begin(), cdf.end());
  density_.resize(n);
  for (std::size_t i = 0; i < n; ++i) density_[i] = static_cast<float>((cdf[i + 1] - cdf[i]) * static_cast<double>(n));
  guide_.resize(n);
  std::size_t bin = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double u = static_cast<double>(k) / static_cast<double>(n);
    while (bin + 1 < n && cdf[bin + 1] <= u) ++bin;
    guide_[k] = static_cast<int>(bin);
  }
}

Distribution1D::Sample Distribution1D::sample(float u) const {
  const int n = size();
  const int k = bin_of(u, n);
  // The answer lies between the bins holding k / n and (k + 1) / n: binary search there for the
  // bin whose cdf interval holds u (the first with cdf_[bin + 1] > u, which skips empty bins).
  const int last = k + 1 < n ? guide_[k + 1] : n - 1;
  const auto begin = cdf_.begin() + guide_[k] + 1;
  const auto end = cdf_.begin() + last + 2;
  int bin = static_cast<int>(std::upper_bound(begin, end, u) - cdf_.begin()) - 1;
  bin = std::clamp(bin, guide_[k], n - 1);
  const float width = cdf_[bin + 1] - cdf_[bin];
  float offset = width > 0.0f ? (u - cdf_[bin]) / width : 0.5f;
  offset = std::clamp(offset, 0.0f, 1.0f - 1e-6f);
  float x = static_cast<float>((static_cast<double>(bin) + offset) / n);
  const float upper = static_cast<float>(static_cast<double>(bin + 1) / n);
  if (x >= upper) x = std::nextafter(upper, 0.0f);
  // Report the density of the bin x falls in, so that sample() and pdf() always agree.
  const int landed = bin_of(x, n);
  return {x, density_[landed], landed};
}

float Distribution1D::pdf(float x) const { return density_[bin_of(x, size())]; }

}  // namespace ttool::render
