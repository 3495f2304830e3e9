// Issue 7: a camera fixed on a shaking power tool. The shake is faster than the frame rate, so each
// frame is a fresh draw around one mount pose; starting each frame's refinement from the mount
// pose (TrackerConfig::mount_prediction) must follow the tool more closely than starting from the
// previous frame's pose, which is itself a draw away from it.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <random>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "synthetic_scene.hpp"
#include "ttool/track/tracker.hpp"

namespace {

using namespace ttool;

constexpr int kFrames = 36;
// Scored after the lock-on and the mount's warm-up (TrackerConfig::mount_warmup_frames = 15).
constexpr int kScoredFrom = 20;

// Half the TTool camera's size, for test speed.
const Camera& camera() {
  static const Camera half = test::tracking_camera().resized(640, 360);
  return half;
}

// The bit in the chuck below the camera, its axis running away from it and slightly up: the
// benchmark's mount, from which the translation along the axis shows only at the tip end.
Pose mount_pose() {
  const double pitch = 13.0 * M_PI / 180.0;
  const Eigen::Vector3d axis(0.0, -std::sin(pitch), std::cos(pitch));
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d::UnitX();
  R.col(1) = axis.cross(Eigen::Vector3d::UnitX());
  R.col(2) = axis;
  return make_pose(R, Eigen::Vector3d(0.0, 45.0, 40.0), "the mount pose");
}

// The camera shakes on its mount: a turn about its own centre of up to 0.5° about each axis and
// a shift of up to 1 mm along each (the benchmark's vibration), drawn afresh for every frame.
std::vector<Pose> shaken_truths() {
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<Pose> truths;
  for (int k = 0; k < kFrames; ++k) {
    const Eigen::Vector3d turn(unit(rng), unit(rng), unit(rng)), shift(unit(rng), unit(rng), unit(rng));
    Pose shake = Pose::Identity();
    shake.linear() = Eigen::AngleAxisd(0.5 * M_PI / 180.0 * turn.norm(), turn.normalized()).toRotationMatrix();
    shake.translation() = shift;
    truths.push_back(shake * mount_pose());
  }
  return truths;
}

// Rendered once per process, one frame per shaken_truths() pose.
const std::vector<cv::Mat>& shaken_frames() {
  static const std::vector<cv::Mat> frames = [] {
    std::vector<cv::Mat> out;
    for (const Pose& truth : shaken_truths()) out.push_back(test::render_tool_frame(truth, camera()));
    return out;
  }();
  return frames;
}

struct Following {
  double tip_mm = 0.0, base_mm = 0.0, axis_deg = 0.0;
  int tracked = 0;
  // A blank frame after the sequence: its status, and how far the last tracked pose and the
  // pose the blank frame leaves are from the mount (tip + base, mm).
  track::TrackStatus blank_status = track::TrackStatus::track;
  double last_from_mount_mm = 0.0, blank_from_mount_mm = 0.0;
};

double tip_plus_base(const Pose& a, const Pose& b) {
  const auto e = test::pose_error(a, b);
  return e.tip_mm + e.base_mm;
}

// One short pass a frame: on this clean, well-lit scene the full refiner recovers any shake
// within the frame from either start, as it cannot on the benchmark's brushed metal and clutter
// (docs/benchmarks.md); a refiner that only goes part of the way shows what the start is worth.
track::TrackerConfig partial_refiner() {
  track::TrackerConfig config;
  config.mount_shake_weight = 0.0;  // the start alone (tests/track/test_mount_prior.cpp has the prior)
  config.segment_scales = {2};
  config.newton_steps_per_pass = 1;
  return config;
}

Following follow(double mount_prediction, const std::vector<Pose>& truths, track::TrackerConfig config) {
  config.mount_prediction = mount_prediction;
  track::Tracker tracker(test::spade_bit_model(), camera(), test::perturbed(truths.front(), 2.0, 2.0, 5), config);
  const std::vector<cv::Mat>& frames = shaken_frames();
  Following f;
  for (int k = 0; k < kFrames; ++k) {
    const track::FrameResult r = tracker.process(frames[static_cast<std::size_t>(k)]);
    if (k < kScoredFrom) continue;
    const auto e = test::pose_error(r.pose, truths[static_cast<std::size_t>(k)]);
    f.tip_mm += e.tip_mm / (kFrames - kScoredFrom);
    f.base_mm += e.base_mm / (kFrames - kScoredFrom);
    f.axis_deg += e.axis_deg / (kFrames - kScoredFrom);
    f.tracked += r.status == track::TrackStatus::track;
    if (k + 1 == kFrames) f.last_from_mount_mm = tip_plus_base(r.pose, mount_pose());
  }
  // No tool in sight: below freeze_below (and below reset_below unless that is 0).
  const cv::Mat blank(camera().height(), camera().width(), CV_8UC3, cv::Scalar(128, 128, 128));
  const track::FrameResult r = tracker.process(blank);
  f.blank_status = r.status;
  f.blank_from_mount_mm = tip_plus_base(r.pose, mount_pose());
  return f;
}

TEST(MountPrediction, FollowsAShakingMountMoreCloselyThanThePreviousPose) {
  const std::vector<Pose> truths = shaken_truths();
  const Following previous = follow(0.0, truths, partial_refiner()), mount = follow(1.0, truths, partial_refiner());
  std::printf("[ metrics  ] from the previous pose: tip %.3f mm, base %.3f mm, axis %.3f deg, %d TRACK\n", previous.tip_mm,
              previous.base_mm, previous.axis_deg, previous.tracked);
  std::printf("[ metrics  ] from the mount pose:    tip %.3f mm, base %.3f mm, axis %.3f deg, %d TRACK\n", mount.tip_mm,
              mount.base_mm, mount.axis_deg, mount.tracked);
  EXPECT_EQ(mount.tracked, kFrames - kScoredFrom);
  EXPECT_LT(mount.tip_mm + mount.base_mm, 0.75 * (previous.tip_mm + previous.base_mm));
  EXPECT_LT(mount.tip_mm, 1.0);
  EXPECT_LT(mount.base_mm, 1.0);
}

// A FREEZE frame does not trust its refinement, but the mount still holds: the pose goes to the
// mount pose (the mean of the tracked frames), nearer the tool's mean place than the last draw.
TEST(MountPrediction, AFreezeFrameHoldsTheMountPose) {
  const std::vector<Pose> truths = shaken_truths();
  // The full refiner, which follows the shake from either start; never RESET, so that the blank
  // frame FREEZEs (the thresholds are the user's to set).
  track::TrackerConfig config;
  config.reset_below = 0.0;
  config.mount_shake_weight = 0.0;  // the prediction alone
  const Following previous = follow(0.0, truths, config), mount = follow(1.0, truths, config);
  std::printf("[ metrics  ] blank frame: %s; from the mount, tip + base: last tracked %.3f mm, after the blank frame %.3f mm "
              "(without the mount prediction %.3f -> %.3f mm)\n",
              std::string(track::to_string(mount.blank_status)).c_str(), mount.last_from_mount_mm, mount.blank_from_mount_mm,
              previous.last_from_mount_mm, previous.blank_from_mount_mm);
  ASSERT_EQ(mount.blank_status, track::TrackStatus::freeze);
  ASSERT_EQ(previous.blank_status, track::TrackStatus::freeze);
  EXPECT_NEAR(previous.blank_from_mount_mm, previous.last_from_mount_mm, 1e-9) << "without it FREEZE keeps the pose";
  // Measured 0.99 mm against 1.77 mm: the mean of 20 tracked draws still carries their errors.
  EXPECT_LT(mount.blank_from_mount_mm, 1.2);
  EXPECT_LT(mount.blank_from_mount_mm, 0.7 * mount.last_from_mount_mm);
}

// The tool at the mount, shaken by a turn of 0.4° and a shift of 0.8 mm, with a grey plate over
// the image below a row near the bit's far end (the near part of the bit): the lines there see neither
// the tool nor the background they learnt, so the frame scores below freeze_below, while the far
// end still shows where the bit went.
struct PlatedFrame {
  cv::Mat bgr;
  Pose truth;
};

const PlatedFrame& plated_frame() {
  static const PlatedFrame frame = [] {
    Pose shake = Pose::Identity();
    shake.linear() = Eigen::AngleAxisd(0.4 * M_PI / 180.0, Eigen::Vector3d(1.0, 1.0, 0.0).normalized()).toRotationMatrix();
    shake.translation() = Eigen::Vector3d(0.0, 0.8, 0.0);
    PlatedFrame out;
    out.truth = shake * mount_pose();
    out.bgr = test::render_tool_frame(out.truth, camera());
    // The plate's edge: 10 % of the way from the far end's image row to the near end's.
    const auto far = camera().project(out.truth * Eigen::Vector3d(0.0, 0.0, 95.0));
    const auto near = camera().project(out.truth * Eigen::Vector3d(0.0, 0.0, 0.0));
    const int row = static_cast<int>(far->y() + 0.1 * (near->y() - far->y()));
    cv::rectangle(out.bgr, cv::Point(0, row), cv::Point(out.bgr.cols - 1, out.bgr.rows - 1), cv::Scalar(128, 128, 128), cv::FILLED);
    return out;
  }();
  return frame;
}

// After the shaken sequence: the plated frame, a blank one, then the plated frame again.
struct Plated {
  track::FrameResult plated, blank, after_blank;
  Pose initial;  // the tracker's T_i
};

Plated track_then_plate(const track::TrackerConfig& config) {
  const std::vector<Pose> truths = shaken_truths();
  track::Tracker tracker(test::spade_bit_model(), camera(), test::perturbed(truths.front(), 2.0, 2.0, 5), config);
  for (const cv::Mat& frame : shaken_frames()) tracker.process(frame);
  Plated p;
  p.initial = tracker.initial_pose();
  // With no line to move it, a FREEZE frame on the blank leaves the pose at the mount.
  const cv::Mat blank(camera().height(), camera().width(), CV_8UC3, cv::Scalar(128, 128, 128));
  p.plated = tracker.process(plated_frame().bgr);
  p.blank = tracker.process(blank);
  p.after_blank = tracker.process(plated_frame().bgr);
  return p;
}

// A FREEZE frame whose visible part still shows the contour reports the mount moved by those lines
// within the vibration (TrackerConfig::freeze_shake_bound): nearer the truth than the mount.
TEST(MountPrediction, AFreezeFrameFollowsTheLinesThatStillSeeTheToolWithinTheShake) {
  track::TrackerConfig config;
  config.reset_below = 0.0;   // the blank frame FREEZEs at the mount pose
  config.freeze_below = 0.5;  // and so does the plated frame, a third of whose lines see the tool
  const Plated moved = track_then_plate(config);
  config.freeze_shake_bound = 0.0;
  const Plated held = track_then_plate(config);
  const Pose& truth = plated_frame().truth;
  const double moved_mm = tip_plus_base(moved.plated.pose, truth), held_mm = tip_plus_base(held.plated.pose, truth);
  std::printf("[ metrics  ] plated frame: %s, score %.3f, %d lines, visible share %.2f; tip + base from the truth: %.3f mm "
              "(holding the mount: %.3f mm)\n",
              std::string(track::to_string(moved.plated.status)).c_str(), moved.plated.score, moved.plated.lines,
              moved.plated.visible_share, moved_mm, held_mm);
  ASSERT_EQ(moved.plated.status, track::TrackStatus::freeze);
  ASSERT_EQ(held.plated.status, track::TrackStatus::freeze);
  ASSERT_EQ(held.blank.status, track::TrackStatus::freeze);
  EXPECT_NEAR(tip_plus_base(held.plated.pose, held.blank.pose), 0.0, 1e-9) << "with the bound at 0 a FREEZE frame holds the mount";
  EXPECT_LT(moved_mm, 0.7 * held_mm);
}

// A RESET frame reports the user's initial pose, but the mount survives it: the lock-on on the next
// frame starts from the mount (TrackerConfig::reset_keeps_mount) instead of from T_i.
TEST(MountPrediction, ARESETKeepsTheMountForTheFramesAfterIt) {
  track::TrackerConfig config;
  config.reset_below = 0.05;  // the blank frame, whose lines score the contour prior (0.01), RESETs
  const Plated kept = track_then_plate(config);
  config.reset_keeps_mount = 0;
  const Plated forgotten = track_then_plate(config);
  const Pose& initial = kept.initial;
  const Pose& truth = plated_frame().truth;
  std::printf("[ metrics  ] blank frame %s; the plated frame after it: %s, tip + base from the truth %.3f mm (mount "
              "forgotten: %s, %.3f mm; T_i is %.3f mm off)\n",
              std::string(track::to_string(kept.blank.status)).c_str(), std::string(track::to_string(kept.after_blank.status)).c_str(),
              tip_plus_base(kept.after_blank.pose, truth), std::string(track::to_string(forgotten.after_blank.status)).c_str(),
              tip_plus_base(forgotten.after_blank.pose, truth), tip_plus_base(initial, truth));
  ASSERT_EQ(kept.blank.status, track::TrackStatus::reset);
  EXPECT_NEAR(tip_plus_base(kept.blank.pose, initial), 0.0, 1e-9) << "RESET reports T_i";
  EXPECT_LT(tip_plus_base(kept.after_blank.pose, truth), 0.5 * tip_plus_base(forgotten.after_blank.pose, truth));
  EXPECT_LT(tip_plus_base(kept.after_blank.pose, truth), 2.0);
}

}  // namespace
