// The refiner on rendered frames of the spade-bit scene: convergence from a rough pose, the
// status machine under full occlusion and after it, no NaN without lines, and clear errors.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "synthetic_scene.hpp"
#include "ttool/core/error.hpp"
#include "ttool/track/tracker.hpp"

namespace {

using namespace ttool;
using track::TrackStatus;

// Frames on the static clean image until the pose settles: a camera fixed on the tool sees the
// same image frame after frame.
track::FrameResult run(track::Tracker& tracker, const cv::Mat& frame, int frames) {
  track::FrameResult r;
  for (int i = 0; i < frames; ++i) r = tracker.process(frame);
  return r;
}

TEST(Tracker, ConvergesFromAPerturbedPoseOnTheTtoolCamera) {
  const Pose truth = test::ground_truth_pose();
  double worst_tip = 0.0, worst_base = 0.0, worst_axis = 0.0, sum_tip = 0.0, sum_base = 0.0, sum_axis = 0.0;
  int tracked = 0;
  const int trials = 6;
  for (int trial = 0; trial < trials; ++trial) {
    const Pose start = test::perturbed(truth, 5.0, 5.0, 100 + static_cast<unsigned>(trial));
    track::Tracker tracker(test::spade_bit_model(), test::tracking_camera(), start);
    const auto r = run(tracker, test::clean_frame(), 10);
    const auto e = test::pose_error(r.pose, truth);
    const auto e0 = test::pose_error(start, truth);
    std::printf("[ metrics  ] trial %d: start tip %.2f base %.2f axis %.2f -> tip %.3f mm base %.3f mm axis %.3f deg, %s score %.3f, %d lines\n",
                trial, e0.tip_mm, e0.base_mm, e0.axis_deg, e.tip_mm, e.base_mm, e.axis_deg,
                std::string(track::to_string(r.status)).c_str(), r.score, r.lines);
    tracked += r.status == TrackStatus::track;
    worst_tip = std::max(worst_tip, e.tip_mm);
    worst_base = std::max(worst_base, e.base_mm);
    worst_axis = std::max(worst_axis, e.axis_deg);
    sum_tip += e.tip_mm;
    sum_base += e.base_mm;
    sum_axis += e.axis_deg;
  }
  std::printf("[ metrics  ] mean tip %.3f mm, base %.3f mm, axis %.3f deg; worst %.3f / %.3f / %.3f\n", sum_tip / trials,
              sum_base / trials, sum_axis / trials, worst_tip, worst_base, worst_axis);
  EXPECT_EQ(tracked, trials);
  EXPECT_LT(worst_tip, 2.0);
  EXPECT_LT(worst_base, 2.0);
  EXPECT_LT(worst_axis, 1.0);
}

// Starts beyond the 5 mm / 5° of a user's rough pose: the lock-on's hypotheses (moved along the
// axis, tilted, shifted) reach the truth from more of them than the given start alone.
TEST(Tracker, TheLockOnsHypothesesReachTheTruthFromFartherStarts) {
  const Pose truth = test::ground_truth_pose();
  const int trials = 10;
  int locked_alone = 0, locked_with_hypotheses = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const Pose start = test::perturbed(truth, 10.0, 8.0, 300 + static_cast<unsigned>(trial));
    for (const int hypotheses : {1, track::TrackerConfig{}.acquisition_hypotheses}) {
      track::TrackerConfig config;
      config.acquisition_hypotheses = hypotheses;
      track::Tracker tracker(test::spade_bit_model(), test::tracking_camera(), start, config);
      const auto r = run(tracker, test::clean_frame(), 10);
      const auto e = test::pose_error(r.pose, truth);
      const bool locked = r.status == TrackStatus::track && e.tip_mm < 2.0 && e.base_mm < 2.0 && e.axis_deg < 2.0;
      std::printf("[ metrics  ] trial %d, %2d hypotheses: tip %.2f mm, base %.2f mm, axis %.2f deg, score %.3f%s\n", trial,
                  hypotheses, e.tip_mm, e.base_mm, e.axis_deg, r.score, locked ? "" : "  (not locked)");
      (hypotheses == 1 ? locked_alone : locked_with_hypotheses) += locked;
    }
  }
  std::printf("[ metrics  ] locked on within 10 frames from starts 10 mm / 8 deg off: %d of %d alone, %d of %d with the hypotheses\n",
              locked_alone, trials, locked_with_hypotheses, trials);
  EXPECT_GE(locked_with_hypotheses, 9);
  EXPECT_GT(locked_with_hypotheses, locked_alone);
}

TEST(Tracker, FullOcclusionFreezesOrResetsNearTheLastGoodPoseAndRecovers) {
  const Pose truth = test::ground_truth_pose();
  track::Tracker tracker(test::spade_bit_model(), test::tracking_camera(), test::perturbed(truth, 3.0, 3.0, 7));
  auto r = run(tracker, test::clean_frame(), 10);
  ASSERT_EQ(r.status, TrackStatus::track);
  // The user validates the locked pose: it becomes T_i.
  tracker.set_initial_pose(tracker.pose());
  const Pose last_good = tracker.pose();
  const double clean_score = r.score;

  double worst_shift = 0.0, worst_score = 0.0;
  for (int i = 0; i < 5; ++i) {
    r = tracker.process(test::occluded_frame());
    std::printf("[ metrics  ] occluded frame %d: %s score %.4f, %d lines\n", i, std::string(track::to_string(r.status)).c_str(), r.score, r.lines);
    EXPECT_TRUE(r.status == TrackStatus::freeze || r.status == TrackStatus::reset) << track::to_string(r.status);
    worst_shift = std::max(worst_shift, (r.pose.translation() - last_good.translation()).norm());
    worst_score = std::max(worst_score, r.score);
  }
  std::printf("[ metrics  ] clean score %.3f, occluded score <= %.4f, pose moved <= %.4f mm\n", clean_score, worst_score,
              worst_shift);
  EXPECT_LT(worst_shift, 1.0);

  // Occlusion over: the tracker locks on again from where it stayed.
  int frames_to_track = -1;
  for (int i = 0; i < 5 && frames_to_track < 0; ++i) {
    r = tracker.process(test::clean_frame());
    if (r.status == TrackStatus::track) frames_to_track = i + 1;
  }
  const auto e = test::pose_error(r.pose, truth);
  std::printf("[ metrics  ] recovered after %d frame(s): tip %.3f mm, axis %.3f deg\n", frames_to_track, e.tip_mm, e.axis_deg);
  EXPECT_EQ(frames_to_track, 1);
  EXPECT_LT(e.tip_mm, 2.0);
}

TEST(Tracker, ZeroLinesFreezesWithoutNaN) {
  // The tool behind the camera: no contour point projects.
  Pose behind = test::ground_truth_pose();
  behind.translation().z() = -300.0;
  track::Tracker tracker(test::spade_bit_model(), test::tracking_camera(), behind);
  const auto r = tracker.process(test::clean_frame());
  EXPECT_EQ(r.lines, 0);
  EXPECT_EQ(r.status, TrackStatus::freeze);
  EXPECT_EQ(r.score, 0.0);
  EXPECT_EQ(r.visible_share, 0.0);
  EXPECT_TRUE(r.pose.matrix().allFinite());
  EXPECT_TRUE(r.pose.isApprox(behind, 0.0));
  // And an all-black frame in front of the tool: lines exist but see no contour.
  track::Tracker dark(test::spade_bit_model(), test::tracking_camera(), test::ground_truth_pose());
  const cv::Mat black(720, 1280, CV_8UC3, cv::Scalar(0, 0, 0));
  const auto d = dark.process(black);
  EXPECT_TRUE(std::isfinite(d.score));
  EXPECT_TRUE(std::isfinite(d.visible_share));
  EXPECT_TRUE(d.pose.matrix().allFinite());
  EXPECT_NE(d.status, TrackStatus::track);
}

TEST(Tracker, PauseNudgeAndResume) {
  const Pose truth = test::ground_truth_pose();
  track::Tracker tracker(test::spade_bit_model(), test::tracking_camera(), truth);
  tracker.pause();
  tracker.nudge_translation(Axis::x, 4.0);
  tracker.nudge_rotation(Axis::y, 3.0);
  auto r = tracker.process(test::clean_frame());
  EXPECT_TRUE(r.paused);
  EXPECT_EQ(r.status, TrackStatus::freeze);
  const auto nudged = test::pose_error(r.pose, truth);
  EXPECT_GT(nudged.base_mm, 3.0);  // paused: the nudge stays, nothing is refined
  tracker.resume();
  r = run(tracker, test::clean_frame(), 8);
  const auto e = test::pose_error(r.pose, truth);
  std::printf("[ metrics  ] nudged by base %.2f mm, axis %.2f deg; after resume tip %.3f mm, axis %.3f deg\n", nudged.base_mm,
              nudged.axis_deg, e.tip_mm, e.axis_deg);
  EXPECT_EQ(r.status, TrackStatus::track);
  EXPECT_LT(e.tip_mm, 2.0);
  // reset() returns to T_i.
  tracker.set_initial_pose(truth);
  tracker.reset();
  EXPECT_TRUE(tracker.pose().isApprox(truth, 1e-12));
}

TEST(Tracker, RollAboutTheToolAxisComesBackAndNeverRunsAway) {
  // 0.3 rad about the bit's own axis: the round shank shows nothing of it, only the paddle does,
  // and the regularised step must bring it back without turning further away.
  const Pose truth = test::ground_truth_pose();
  Pose start = truth;
  start.linear() = truth.linear() * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  track::Tracker tracker(test::spade_bit_model(), test::tracking_camera(), start);
  const auto r = run(tracker, test::clean_frame(), 10);
  const Eigen::Matrix3d relative = truth.linear().transpose() * r.pose.linear();
  const double roll = std::atan2(relative(1, 0), relative(0, 0));
  std::printf("[ metrics  ] start roll 0.300 rad -> %.3f rad \n", roll);
  EXPECT_TRUE(std::isfinite(roll));
  EXPECT_LT(std::abs(roll), 0.3 + 1e-6);  // never turned further away
}

TEST(Tracker, RejectsFramesOfTheWrongSizeOrType) {
  track::Tracker tracker(test::spade_bit_model(), test::tracking_camera(), test::ground_truth_pose());
  EXPECT_THROW(tracker.process(cv::Mat(360, 640, CV_8UC3, cv::Scalar(0, 0, 0))), Error);
  EXPECT_THROW(tracker.process(cv::Mat(720, 1280, CV_8UC1, cv::Scalar(0))), Error);
  track::TrackerConfig bad;
  bad.freeze_below = 0.001;  // below reset_below
  EXPECT_THROW(track::Tracker(test::spade_bit_model(), test::tracking_camera(), test::ground_truth_pose(), bad), Error);
  // The occlusion, lock-on and status settings are checked too.
  for (int which = 0; which < 11; ++which) {
    track::TrackerConfig c;
    if (which == 0) c.line_probability_min = 1.0;
    if (which == 1) c.tukey_cutoff_sigmas = -1.0;
    if (which == 2) c.partly_hidden_below = 1.5;
    if (which == 3) c.axial_hold_weight = -1.0;
    if (which == 4) c.acquisition_hypotheses = 0;
    if (which == 5) c.acquisition_generations = 0;
    if (which == 6) c.acquisition_offset_deg = -1.0;
    if (which == 7) c.acquisition_offset_mm = -1.0;
    if (which == 8) c.acquisition_margin = 1.0;
    if (which == 9) c.freeze_shake_bound = -1.0;
    if (which == 10) c.reset_keeps_mount = 2;
    EXPECT_THROW(track::Tracker(test::spade_bit_model(), test::tracking_camera(), test::ground_truth_pose(), c), Error) << which;
  }
}

TEST(Tracker, MillisecondsPerFrameOnOneThread) {
  const Pose truth = test::ground_truth_pose();
  track::Tracker tracker(test::spade_bit_model(), test::tracking_camera(), test::perturbed(truth, 2.0, 1.0, 3));
  run(tracker, test::clean_frame(), 3);
  std::vector<double> ms;
  for (int i = 0; i < 20; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    tracker.process(test::clean_frame());
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  std::printf("[ metrics  ] ms per frame, one thread: median %.2f, p95 %.2f\n", ms[10], ms[18]);
  // The goal is 5 ms; the bound leaves room for a loaded machine and sanitiser builds.
  EXPECT_LT(ms[10], 100.0);
}

}  // namespace
