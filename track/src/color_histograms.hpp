#pragma once
// Foreground and background colour statistics: RGB histograms and the per-bin log-odds that a
// pixel of that colour belongs to the tool.
#include <opencv2/core.hpp>
#include <vector>

namespace ttool::track {

class ColorHistograms {
 public:
  explicit ColorHistograms(int bins_per_channel);

  int bin(const cv::Vec3b& bgr) const {
    return ((bgr[2] >> shift_) * bins_ + (bgr[1] >> shift_)) * bins_ + (bgr[0] >> shift_);
  }
  // log(p_f / p_b) of the pixel posterior, bounded so no single pixel decides a segment.
  float log_odds(const cv::Vec3b& bgr) const { return log_odds_[static_cast<std::size_t>(bin(bgr))]; }

  // Blends the histograms of these samples (bin indices) in at the given rates; the first call
  // after clear() takes them as they are. A side without samples keeps its histogram.
  void learn(const std::vector<int>& foreground_bins, const std::vector<int>& background_bins, double rate_foreground,
             double rate_background);
  bool initialised() const { return initialised_; }
  void clear();

 private:
  void update_log_odds();
  int bins_;
  int shift_;
  bool initialised_ = false;
  std::vector<double> foreground_, background_;
  std::vector<float> log_odds_;
};

}  // namespace ttool::track
