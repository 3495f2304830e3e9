#pragma once
#include <string_view>
#include <vector>

namespace ttool::track {

// TTool's supervision of the refiner, decided per frame from the mean contour probability.
enum class TrackStatus {
  track,   // the refined pose is kept and the colour statistics learn from it
  freeze,  // nothing is learnt: the pose stays at the mount pose (or where it was, without one),
           // moved only by the lines that still see the tool, within the shake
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
  // Locking on from several starts (docs/tracker.md, "Locking on"). A start 5 mm / 5° off can
  // settle where the contour fits nearly as well, most often slid along the tool axis and tilted
  // (a camera looking down the bit sees that least), and the colour statistics learnt there then
  // hold it. So the lock-on refines from `acquisition_hypotheses` starts: the given pose, then the
  // same moved by ± acquisition_offset_mm along the tool axis (model z), tilted by
  // ± acquisition_offset_deg about the model's x and y axes through its centre, and shifted by
  // ± acquisition_offset_mm along x and y; each learns its own colour statistics at its refined
  // pose, and the best contour score wins, another start replacing the best only when it scores
  // `acquisition_margin` higher. Then `acquisition_generations` − 1 more searches run around the
  // winner. 1 hypothesis: the given start alone (TTool's behaviour).
  int acquisition_hypotheses = 11;
  double acquisition_offset_mm = 5.0;
  double acquisition_offset_deg = 4.0;
  int acquisition_generations = 3;
  double acquisition_margin = 0.05;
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

  // Occlusion by the wood (issue 7). A line whose contour probability P(h|C), at its own scale,
  // is below `line_probability_min` does not see the tool's contour (both sides read as
  // background where the bit is inside the beam, or its evidence is flat) and is left out of the
  // pose update, so a hidden part of the bit does not pull the model. Low on purpose: on the
  // benchmark's 1-spp frames half the lines of a bit in the air score below 0.5 (clutter, noise),
  // and 0.05 measured best of 0, 0.05, 0.2, 0.5 (docs/benchmarks.md, "Tracker").
  double line_probability_min = 0.05;
  // Tukey's biweight on each line's residual, cut off at this many of the line's standard
  // deviations (0 switches it off): a line locked on clutter or on the wood's edge stops pulling.
  // 2 measured best of 1.5, 2, 3.
  double tukey_cutoff_sigmas = 2.0;
  // When fewer than this share of the lines see the contour, the bit counts as partly hidden: the
  // lines at its tip end (contour normal within 45° of the tool axis, +z) are left out, because
  // what they see is the edge of the wood, not the tip, and the translation along the axis,
  // which the bit's sides barely show, is held to the frame's prediction with
  // `axial_hold_weight` (px² per mm², like the Tikhonov weights).
  double partly_hidden_below = 0.45;
  double axial_hold_weight = 1000.0;

  // The mount (issue 7). The camera is fixed on the power tool and the bit in its chuck, so the
  // true pose stays within the mount's vibration of one mean pose, while the image pins the
  // translation along a bit's axis only weakly (the camera looks along it): frame by frame that
  // translation random-walks by millimetres. The mount pose is the mean of the TRACK poses since
  // the last pose given from outside, after a warm-up (a running mean of rate `mount_learning_rate` once there
  // are more than 1 / rate of them); every step holds the axial translation (model z) to it with
  // `mount_axial_weight` px² per mm², like the Tikhonov weights: weak against lines that see the
  // tip, decisive where none do. Off (0) by default: on the benchmark its gain was within the
  // run-to-run spread and, without the warm-up, it kept the lock-on error (docs/tracker.md).
  double mount_axial_weight = 0.0;
  double mount_learning_rate = 0.05;
  // TRACK frames after a pose given from outside that do not enter the mean: the refiner is still
  // converging from the user's rough pose, and the mean must not hold what it has not corrected.
  int mount_warmup_frames = 15;
  // Where a tracked frame's refinement starts, and where a FREEZE frame leaves the pose: 0 at the
  // previous frame's pose (TTool's behaviour), 1 at the mount pose once there is one, between
  // them in proportion. A power tool shakes faster than the frame rate, so each frame is a fresh
  // draw around the mount pose, which is nearer to it on average than the previous draw is
  // (benchmark, tip / base: 3.03 / 3.28 mm -> 2.43 / 2.86 mm, docs/benchmarks.md). Set 0 for a camera that
  // is not fixed to the tool.
  double mount_prediction = 1.0;
  // The shake prior (issue 7). Once there is a mount pose, every tracked frame's steps also
  // minimise mount_shake_weight · (|ω_s|² / σ_r² + |t_s|² / σ_t²), S = (ω_s, t_s) the motion of
  // the camera from the mount pose (T = S · T_mount), σ_r = mount_shake_deg, σ_t = mount_shake_mm:
  // the vibration of the camera on its tool, a turn about its own centre and a shift (the issue's
  // ±0.5° and ±1 mm). It decides what the lines cannot (the tilt of a bit that shows only its front
  // disc, the axial place of a bit whose tip is in the wood) and gives way where they can. 2
  // measured best of 0.3, 1, 2, 3, 10 and 100 (docs/tracker.md, "The shake prior"). 0 switches it
  // off; set it to 0 with mount_prediction for a camera that is not fixed to the tool.
  double mount_shake_weight = 2.0;
  double mount_shake_deg = 0.5;
  double mount_shake_mm = 1.0;
  // A FREEZE frame is not trusted, but with the shake prior on its refinement started at the mount
  // pose and moved only as far as the lines that still see the contour asked: the bit drilling,
  // its visible part measured. When that motion from the mount stays within `freeze_shake_bound`
  // shake σ (both the turn and the shift), the frame reports it; otherwise, or with 0, the mount
  // pose itself. Nothing is learnt from a FREEZE frame either way (docs/tracker.md, "FREEZE and
  // RESET on a fixed mount").
  double freeze_shake_bound = 2.0;
  // 1: a RESET frame reports the user's initial pose T_i, but the tracker keeps the mount pose it
  // has learnt, and locks on again from it under the shake prior; the camera is still fixed on the
  // tool, and the mount is a better start than T_i. 0: a RESET forgets the mount (TTool's
  // behaviour, and always after set_pose(), reset() and the nudges, where the user corrects it).
  int reset_keeps_mount = 1;

  // Colour statistics: RGB histograms with this many bins per channel (a power of two), learnt
  // from pixels along the lines after each tracked frame.
  int histogram_bins = 16;
  double learning_rate_foreground = 0.2;
  double learning_rate_background = 0.2;
  double histogram_line_length_px = 18.0;
};

}  // namespace ttool::track
