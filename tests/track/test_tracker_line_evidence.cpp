// The correspondence line's evidence (track/src/correspondence_line.cpp) against the textbook
// sums it shortcuts: the contour probability over every segment with the exact smoothed step at
// every offset, and the contour distribution over the candidate windows.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../../track/src/correspondence_line.hpp"

namespace {

using namespace ttool;

struct Exact {
  double contour_probability, mean_segments, variance_segments2;
};

double step(const track::TrackerConfig& c, double x) {
  return 0.5 - c.function_amplitude * std::tanh(x / (2.0 * c.function_slope));
}

double log_term(double p, double h) { return std::log(h * p + (1.0 - h) * (1.0 - p)); }

double log_sum_exp(const std::vector<double>& v) {
  double top = v[0];
  for (double x : v) top = std::max(top, x);
  double sum = 0.0;
  for (double x : v) sum += std::exp(x - top);
  return top + std::log(sum);
}

Exact exact(const track::TrackerConfig& c, const std::vector<float>& log_odds) {
  const int F = c.function_length, D = c.distribution_length, S = F + D - 1;
  std::vector<double> p(log_odds.size());
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = 1.0 / (1.0 + std::exp(-static_cast<double>(log_odds[i])));
  std::vector<double> whole, window;
  for (int k = 0; k < D; ++k) {
    const double t = k + 0.5 * F - 0.5 * S;
    double all = std::log(c.contour_prior / D), win = 0.0;
    for (int i = 0; i < S; ++i) {
      const double term = log_term(p[static_cast<std::size_t>(i)], step(c, i + 0.5 - 0.5 * S - t));
      all += term;
      if (i >= k && i < k + F) win += term;
    }
    whole.push_back(all);
    window.push_back(win);
  }
  const double contour = log_sum_exp(whole);
  double tool = std::log(0.5 * (1.0 - c.contour_prior)), background = tool;
  for (double pf : p) {
    tool += log_term(pf, 0.5 + c.function_amplitude);
    background += log_term(pf, 0.5 - c.function_amplitude);
  }
  whole.push_back(tool);
  whole.push_back(background);
  const double norm = log_sum_exp(window);
  double mean = 0.0, second = 0.0;
  for (int k = 0; k < D; ++k) {
    const double w = std::exp(window[static_cast<std::size_t>(k)] - norm), t = k + 0.5 * F - 0.5 * S;
    mean += w * t;
    second += w * t * t;
  }
  return {std::exp(contour - log_sum_exp(whole)), mean, std::max(second - mean * mean, c.min_variance_segments2)};
}

// Compared in log-odds where that is meaningful in doubles, else absolutely.
double probability_difference(double a, double b) {
  const auto inner = [](double p) { return p > 1e-9 && p < 1.0 - 1e-9; };
  if (inner(a) && inner(b)) return std::abs(std::log(a / (1.0 - a)) - std::log(b / (1.0 - b)));
  return std::abs(a - b) * 1e6;  // 1e-8 apart at the extremes counts like 0.01 in log-odds
}

TEST(TrackerLineEvidence, MatchesTheExactSumsOnRandomLines) {
  const track::TrackerConfig config;
  const track::LineModel model(config);
  std::mt19937 rng(5);
  std::normal_distribution<float> noise(0.0f, 1.5f);
  std::uniform_int_distribution<int> edge(0, model.segments());
  std::uniform_int_distribution<int> kind(0, 3);
  double worst_logit = 0.0, worst_mean = 0.0;
  for (int trial = 0; trial < 400; ++trial) {
    // Tool then background with an edge somewhere (or nowhere), plus noise: every regime the
    // refiner meets, from a clean contour to a line on a hidden part.
    std::vector<float> log_odds(static_cast<std::size_t>(model.segments()));
    const int at = edge(rng), what = kind(rng);
    for (int i = 0; i < model.segments(); ++i) {
      const float level = what == 0 ? -3.0f : what == 1 ? 3.0f : (i < at ? 3.0f : -3.0f);
      log_odds[static_cast<std::size_t>(i)] = level + noise(rng);
    }
    const auto fast = model.evaluate(log_odds, 2);
    const Exact e = exact(config, log_odds);
    worst_logit = std::max(worst_logit, probability_difference(fast.contour_probability, e.contour_probability));
    worst_mean = std::max(worst_mean, std::abs(fast.distribution.mean_px - 2.0 * e.mean_segments));
    EXPECT_NEAR(fast.distribution.variance_px2, 4.0 * e.variance_segments2, 1e-9);
  }
  std::printf("[ metrics  ] 400 lines: worst |logit P(h|C) - exact| %.5f, worst |mean - exact| %.2e px\n", worst_logit, worst_mean);
  // The shortcut takes the step as saturated beyond a candidate's window (within 3e-4 of it).
  EXPECT_LT(worst_logit, 0.02);
  EXPECT_LT(worst_mean, 1e-9);
}

}  // namespace
