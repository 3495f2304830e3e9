#include "color_histograms.hpp"

#include <algorithm>
#include <cmath>

namespace ttool::track {

namespace {
// Pixel posteriors are kept within [0.01, 0.99]: a colour seen only on one side so far is strong
// evidence, not proof.
constexpr double kMaxPixelLogOdds = 4.595;  // log(0.99 / 0.01)
// Tiny priors for colours seen on neither side. Everything that is not the tool is background,
// so an unseen colour leans to the background (p_f = 0.2): a new occluder reads as "no tool".
constexpr double kForegroundPrior = 1e-7;
constexpr double kBackgroundPrior = 4e-7;

std::vector<double> normalised_counts(const std::vector<int>& bins, std::size_t size) {
  std::vector<double> h(size, 0.0);
  for (int b : bins) h[static_cast<std::size_t>(b)] += 1.0;
  for (double& v : h) v /= static_cast<double>(bins.size());
  return h;
}

void blend(std::vector<double>& h, const std::vector<int>& bins, double rate, bool first) {
  if (bins.empty()) return;
  const std::vector<double> fresh = normalised_counts(bins, h.size());
  for (std::size_t i = 0; i < h.size(); ++i) h[i] = first ? fresh[i] : (1.0 - rate) * h[i] + rate * fresh[i];
}
}  // namespace

ColorHistograms::ColorHistograms(int bins_per_channel) : bins_(bins_per_channel), shift_(0) {
  while ((256 >> shift_) > bins_) ++shift_;
  const auto size = static_cast<std::size_t>(bins_) * bins_ * bins_;
  foreground_.assign(size, 0.0);
  background_.assign(size, 0.0);
  log_odds_.assign(size, 0.0f);
}

void ColorHistograms::clear() {
  std::fill(foreground_.begin(), foreground_.end(), 0.0);
  std::fill(background_.begin(), background_.end(), 0.0);
  std::fill(log_odds_.begin(), log_odds_.end(), 0.0f);
  initialised_ = false;
}

void ColorHistograms::learn(const std::vector<int>& foreground_bins, const std::vector<int>& background_bins,
                            double rate_foreground, double rate_background) {
  if (foreground_bins.empty() || background_bins.empty()) {
    if (!initialised_) return;  // one side alone cannot start the statistics
  }
  blend(foreground_, foreground_bins, rate_foreground, !initialised_);
  blend(background_, background_bins, rate_background, !initialised_);
  initialised_ = true;
  update_log_odds();
}

void ColorHistograms::update_log_odds() {
  for (std::size_t i = 0; i < log_odds_.size(); ++i) {
    const double v = std::log((foreground_[i] + kForegroundPrior) / (background_[i] + kBackgroundPrior));
    log_odds_[i] = static_cast<float>(std::clamp(v, -kMaxPixelLogOdds, kMaxPixelLogOdds));
  }
}

}  // namespace ttool::track
