#pragma once
// One correspondence line: segments sampled along a projected contour normal, the discrete
// distribution of the contour's position on it (SRT3D's smoothed-step model) and the probability
// that the line sees a contour at all.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "color_histograms.hpp"
#include "ttool/track/tracker_config.hpp"

namespace ttool::track {

struct LineGeometry {
  Eigen::Vector2d centre;  // pixel
  Eigen::Vector2d normal;  // unit, pointing out of the tool
  int scale = 1;           // pixels per segment
  double inside_px = 0.0;  // how far the tool continues inwards (from the viewpoint model)
  double outside_px = 0.0;
};

struct ContourDistribution {
  double mean_px = 0.0;      // along the normal, from the line centre
  double variance_px2 = 0.0;
};

// What one line's segments say: where its contour is, and whether there is one at all.
struct LineEvidence {
  ContourDistribution distribution;
  // P(contour on the line | data) against "all tool" and "all background".
  double contour_probability = 0.0;
};

class LineModel {
 public:
  explicit LineModel(const TrackerConfig& config);
  int segments() const { return segments_; }

  // Segment log-odds of belonging to the tool; 0 (no evidence) for segments off the image or
  // beyond where the model says the tool or the background ends. False when the line cannot be
  // used: the stretch either side of its centre is off the image or not tool and background.
  bool sample(const cv::Mat& bgr, const ColorHistograms& histograms, const LineGeometry& line,
              std::vector<float>& log_odds) const;
  // The contour distribution over the candidate positions (windows of function_length segments)
  // and the contour probability over all the segments, with prior contour_prior for the contour
  // (spread over the candidate positions) and the rest split evenly between all tool and all
  // background. Both in one pass: the refiner needs them for every line of every pass.
  LineEvidence evaluate(const std::vector<float>& log_odds, int scale) const;

 private:
  double smoothed_step(double x_segments) const;
  int function_length_, distribution_length_, segments_;
  double amplitude_, slope_, min_variance_, contour_prior_;
  // h_f at the fixed offsets the distribution and the contour probability use.
  std::vector<double> window_step_;  // [j], j < function_length
};

}  // namespace ttool::track
