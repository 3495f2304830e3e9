#include "correspondence_line.hpp"

#include <algorithm>
#include <cmath>

namespace ttool::track {

namespace {
// log(h_f p_f + h_b p_b): the likelihood of a segment whose tool probability is p_f.
double log_term(double p_f, double h_f) { return std::log(h_f * p_f + (1.0 - h_f) * (1.0 - p_f)); }

std::vector<double> tool_probabilities(const std::vector<float>& log_odds) {
  std::vector<double> p(log_odds.size());
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = 1.0 / (1.0 + std::exp(-static_cast<double>(log_odds[i])));
  return p;
}

double log_sum_exp(const std::vector<double>& v) {
  const double top = *std::max_element(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += std::exp(x - top);
  return top + std::log(sum);
}
}  // namespace

LineModel::LineModel(const TrackerConfig& config)
    : function_length_(config.function_length),
      distribution_length_(config.distribution_length),
      segments_(config.function_length + config.distribution_length - 1),
      amplitude_(config.function_amplitude),
      slope_(config.function_slope),
      min_variance_(config.min_variance_segments2),
      contour_prior_(config.contour_prior) {
  const double half_window = 0.5 * function_length_;
  for (int j = 0; j < function_length_; ++j) window_step_.push_back(smoothed_step(j + 0.5 - half_window));
}

double LineModel::smoothed_step(double x) const { return 0.5 - amplitude_ * std::tanh(x / (2.0 * slope_)); }

bool LineModel::sample(const cv::Mat& bgr, const ColorHistograms& histograms, const LineGeometry& line,
                       std::vector<float>& log_odds) const {
  log_odds.assign(static_cast<std::size_t>(segments_), 0.0f);
  const double half = 0.5 * segments_;
  const int width = bgr.cols, height = bgr.rows;
  for (int i = 0; i < segments_; ++i) {
    const double start = (i - half) * line.scale;
    const double centre = start + 0.5 * line.scale;
    if (centre < -line.inside_px || centre > line.outside_px) continue;
    float sum = 0.0f;
    bool on_image = true;
    for (int j = 0; j < line.scale && on_image; ++j) {
      const Eigen::Vector2d p = line.centre + (start + j + 0.5) * line.normal;
      const int x = static_cast<int>(std::lround(p.x())), y = static_cast<int>(std::lround(p.y()));
      if (x < 0 || y < 0 || x >= width || y >= height) {
        on_image = false;
        break;
      }
      // Pixels of a segment are independent evidence: their log-odds add.
      sum += histograms.log_odds(bgr.ptr<cv::Vec3b>(y)[x]);
    }
    if (on_image) log_odds[static_cast<std::size_t>(i)] = sum;
  }
  // The line is usable when the stretch just either side of the contour is on the image and
  // belongs, by the model, to the tool and to the background.
  const Eigen::Vector2d a = line.centre - 0.5 * line.scale * line.normal, b = line.centre + 0.5 * line.scale * line.normal;
  auto on = [&](const Eigen::Vector2d& p) { return p.x() >= -0.5 && p.y() >= -0.5 && p.x() < width - 0.5 && p.y() < height - 0.5; };
  return on(a) && on(b) && line.inside_px >= 0.5 * line.scale && line.outside_px >= 0.5 * line.scale;
}

LineEvidence LineModel::evaluate(const std::vector<float>& log_odds, int scale) const {
  const std::vector<double> p = tool_probabilities(log_odds);
  const auto segments = static_cast<std::size_t>(segments_);
  // Prefix sums of the saturated steps: tool_before[i] = Σ_{<i} log(h p + ...) with h = ½ + a (a
  // segment well inside the contour), background_from[i] = Σ_{>=i} with h = ½ − a.
  std::vector<double> tool_before(segments + 1, 0.0), background_from(segments + 1, 0.0);
  for (std::size_t i = 0; i < segments; ++i) tool_before[i + 1] = tool_before[i] + log_term(p[i], 0.5 + amplitude_);
  for (std::size_t i = segments; i-- > 0;) background_from[i] = background_from[i + 1] + log_term(p[i], 0.5 - amplitude_);

  std::vector<double> window(static_cast<std::size_t>(distribution_length_)), whole(window.size() + 2);
  const double log_contour_prior = std::log(contour_prior_ / distribution_length_);
  for (int k = 0; k < distribution_length_; ++k) {
    double sum = 0.0;
    for (int j = 0; j < function_length_; ++j) sum += log_term(p[static_cast<std::size_t>(k + j)], window_step_[static_cast<std::size_t>(j)]);
    const auto kk = static_cast<std::size_t>(k);
    window[kk] = sum;
    // Beyond its window a candidate's step is within 3e-4 of saturated (|x| >= 4.5 segments at
    // the default slope), so the whole line's likelihood is the window's plus the saturated sums.
    whole[kk] = log_contour_prior + tool_before[kk] + sum + background_from[kk + static_cast<std::size_t>(function_length_)];
  }
  const double log_contour = log_sum_exp(std::vector<double>(whole.begin(), whole.end() - 2));
  whole[window.size()] = std::log(0.5 * (1.0 - contour_prior_)) + tool_before[segments];
  whole[window.size() + 1] = std::log(0.5 * (1.0 - contour_prior_)) + background_from[0];

  LineEvidence evidence;
  evidence.contour_probability = std::exp(log_contour - log_sum_exp(whole));
  const double norm = log_sum_exp(window);
  const double half_window = 0.5 * function_length_;
  double mean = 0.0, second = 0.0;
  for (int k = 0; k < distribution_length_; ++k) {
    const double pk = std::exp(window[static_cast<std::size_t>(k)] - norm);
    const double t = k + half_window - 0.5 * segments_;  // candidate contour, segments from the centre
    mean += pk * t;
    second += pk * t * t;
  }
  const double variance = std::max(second - mean * mean, min_variance_);
  evidence.distribution = {mean * scale, variance * scale * scale};
  return evidence;
}

}  // namespace ttool::track
