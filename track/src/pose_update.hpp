#pragma once
// The regularised Gauss–Newton step of the refiner on its correspondence lines, with the
// occlusion handling of issue 7: lines that do not see the contour are left out, the rest are
// weighted robustly, and while the bit is partly hidden the translation along the tool axis is
// held to the frame's prediction instead of following the lines at the hidden tip.
#include <Eigen/Core>
#include <vector>

#include "correspondence_line.hpp"
#include "ttool/core/camera.hpp"
#include "ttool/core/pose.hpp"
#include "ttool/track/tracker_config.hpp"

namespace ttool::track {

struct Line {
  Eigen::Vector3d position_model;
  Eigen::Vector3d normal_model;  // unit, out of the tool, model frame
  LineGeometry geometry;
  ContourDistribution distribution;
  std::vector<float> log_odds;
  // P(h|C) of this line at its own scale: near 1 where it sees the contour, near 0 where both
  // sides read as background (the part of the bit inside the wood) or as tool.
  double contour_probability = 0.0;
};

// What the step is regularised towards on this frame.
struct StepPrior {
  Pose prediction;  // the pose the frame started from
  // True while the bit is partly hidden (too few lines see the contour): the lines at the tip end
  // are left out and the axial translation is held to `prediction`.
  bool partly_hidden = false;
  // The mount pose (the mean of the TRACK poses): the axial translation is held to it with
  // config.mount_axial_weight. Null until the tracker has one, or when the weight is 0.
  const Pose* mount = nullptr;
  // The mount pose the camera shakes about (TrackerConfig::mount_shake_weight). Null until the
  // tracker has one, while it acquires, or when the weight is 0.
  const Pose* shake_centre = nullptr;
};

// A line of the tip end: its contour normal points along the tool axis (+z, the canonical frame),
// so it is the only kind of line that pins the axial translation and the first to be hidden.
bool is_tip_end_line(const Line& line);

// The weight a line gets in the step from its contour probability: 0 below
// config.line_probability_min, so a hidden part of the bit does not pull the model.
double line_weight(const Line& line, const TrackerConfig& config, const StepPrior& prior);

// One step on the lines' contour distributions in the model frame, T ← T · exp([ω, v]): minimises
// Σ w_i ρ((d_i − μ_i) / σ_i) + θᵀΛθ + λ_axial (a + v_z)², with ρ Tukey's biweight, Λ the Tikhonov
// damping of the step, a the axial offset of T from the prediction (only while partly hidden) and,
// with a mount pose, + λ_mount (o + v_z)², o the axial offset of T from the mount, and with a
// shake centre, the shake prior on the camera's motion from it (TrackerConfig::mount_shake_weight).
// A step that is not finite is not applied. Returns the number of lines that carried weight.
int newton_step(const Camera& camera, const std::vector<Line>& lines, const TrackerConfig& config, const StepPrior& prior,
                Pose& T);

}  // namespace ttool::track
