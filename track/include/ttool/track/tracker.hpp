#pragma once
// The runtime tracker a host AR application embeds: construct it once with the tool's tracker
// model, the calibrated camera and the user's initial pose, then call process() on every frame.
//
//   auto model = ttool::track::load_tracker_model(library, "auger_drill_bit_20_235");
//   ttool::track::Tracker tracker(model, camera, initial_pose);
//   while (grab(frame)) {
//     const auto r = tracker.process(frame);  // BGR, 8 bit, the camera's full (distorted) image
//     if (r.status == ttool::track::TrackStatus::track) draw(r.pose);
//   }
#include <Eigen/Core>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "ttool/core/camera.hpp"
#include "ttool/core/pose.hpp"
#include "ttool/core/pose_input.hpp"
#include "ttool/track/tracker_config.hpp"
#include "ttool/track/viewpoint_model.hpp"

namespace ttool::track {

struct FrameResult {
  TrackStatus status = TrackStatus::freeze;
  double score = 0.0;  // mean contour probability of the selected lines, 0 with none; never NaN
  int lines = 0;       // correspondence lines the score is the mean of
  // Share of those lines that see the contour (P(h|C) >= line_probability_min): below
  // partly_hidden_below the bit counts as partly hidden (docs/tracker.md, occlusion).
  double visible_share = 0.0;
  bool paused = false;
  Pose pose = Pose::Identity();  // T_cm after this frame, mm
};

class Tracker {
 public:
  // Throws ttool::Error for a model without views, an image size the camera does not have (at
  // process()), or a configuration out of range.
  Tracker(ViewpointModel model, Camera camera, const Pose& initial_pose, TrackerConfig config = {});
  ~Tracker();
  Tracker(Tracker&&) noexcept;
  Tracker& operator=(Tracker&&) noexcept;

  // One camera frame: CV_8UC3 BGR, the camera's size, not undistorted (the distortion is in the
  // projection). Refines the pose, decides the status and, in TRACK, updates the colour statistics.
  FrameResult process(const cv::Mat& bgr);

  const Pose& pose() const;
  const Pose& initial_pose() const;
  // T_i, where RESET returns to; e.g. the pose the user has just validated.
  void set_initial_pose(const Pose& pose);
  // Moves the current pose; the colour statistics are kept.
  void set_pose(const Pose& pose);
  // Back to T_i, and the colour statistics are learnt afresh on the next frame.
  void reset();

  // While paused, process() only scores the current pose (status FREEZE, paused = true).
  void pause();
  void resume();
  bool paused() const;
  // The manual pose input (core/pose_input.hpp): moves along a camera axis or turns about a
  // model axis through the model's centre.
  void nudge_translation(Axis camera_axis, double millimetres);
  void nudge_rotation(Axis model_axis, double degrees);

  // The model contour at the current pose: the nearest view's contour points, projected through
  // the distorted camera (pixels; points that do not project are left out).
  std::vector<Eigen::Vector2d> projected_contour() const;

  const TrackerConfig& config() const;
  const Camera& camera() const;
  const ViewpointModel& model() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace ttool::track
