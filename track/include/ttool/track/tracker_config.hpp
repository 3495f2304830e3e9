#pragma once
#include <string_view>
#include <vector>

namespace ttool::track {

// TTool's supervision of the refiner, decided per frame from the mean contour probability.
enum class TrackStatus {
  track,   // the refined pose is kept and the colour statistics learn from it
  freeze,  // the update is dropped: the pose stays where it was
  reset,   // the pose goes back to the user's initial pose T_i
};
std::string_view to_string(TrackStatus status);  // "TRACK", "FREEZE", "RESET"

struct TrackerConfig {
  // Status thresholds on the mean contour probability <P(h|C)> of the selected lines (TTool's values).
  double reset_below = 0.00625;
  double freeze_below = 0.1;
  // Prior probability that a line shows a contour, against "all tool" and "all background"
  // (the rest, split evenly). A line without evidence either way scores this prior, so it sits
  // between the two thresholds: a blank or unreadable image FREEZEs instead of TRACKing.
  double contour_prior = 0.01;

  // Coarse to fine: one correspondence pass per entry, the entry being the length in pixels of one
  // line segment; pixels are averaged within a segment, so coarse passes see farther and
  // smoother without resampling the image.
  std::vector<int> segment_scales = {6, 4, 2, 1, 1};
  int newton_steps_per_pass = 2;
  // Locking on from the user's rough pose (at the start, after set_pose(), reset() or RESET):
  // up to this many coarse-to-fine rounds on one frame, the colour statistics relearnt at the
  // refined pose between rounds, until the score reaches freeze_below. Once tracking, one round.
  int acquisition_rounds = 4;
  // Correspondence lines: `distribution_length` candidate contour positions, each judged over a
  // window of `function_length` segments (so a line has function + distribution − 1 segments).
  int function_length = 8;
  int distribution_length = 12;
  // The smoothed step h_f(x) = 1/2 − amplitude · tanh(x / (2 slope)), x in segments.
  double function_amplitude = 0.43;
  double function_slope = 0.5;
  // Variance floor of a line's contour position, in segments²: keeps one sharp line from
  // dominating the step.
  double min_variance_segments2 = 0.25;

  // Tikhonov regularisation of the Newton step, in px² per rad² and per mm². Directions the
  // image cannot see (the roll of a drill bit about its own axis) stay put.
  double tikhonov_rotation = 5000.0;
  double tikhonov_translation = 2.0;

  // Colour statistics: RGB histograms with this many bins per channel (a power of two), learnt
  // from pixels along the lines after each tracked frame.
  int histogram_bins = 16;
  double learning_rate_foreground = 0.2;
  double learning_rate_background = 0.2;
  double histogram_line_length_px = 18.0;
};

}  // namespace ttool::track
