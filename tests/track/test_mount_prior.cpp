// Issue 7: the mount priors. The camera is fixed on the tool, so a translation along the bit's
// axis that the lines cannot see must go back to the mount pose instead of staying wherever
// noise left it; in the directions the lines do see, the prior must not move the pose. Both the
// axial prior (mount_axial_weight) and the shake prior (mount_shake_weight) are held to that.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <vector>

#include "../../track/src/pose_update.hpp"
#include "ttool/core/camera.hpp"

namespace {

using namespace ttool;
using namespace ttool::track;

Camera test_camera() { return Camera::pinhole(640, 480, 500.0, 500.0, 320.0, 240.0); }

// A cylinder of radius 5 along model z, 30 to 90 mm, seen from the side 200 mm away: contour
// lines on its two sides only (normals ±x), so they see x but not z. Each line's contour sits
// exactly where the model at `truth` projects it.
std::vector<Line> side_lines(const Camera& camera, const Pose& truth, const Pose& current) {
  std::vector<Line> lines;
  for (int side = -1; side <= 1; side += 2) {
    for (double z = 30.0; z <= 90.0; z += 5.0) {
      Line line;
      line.position_model = Eigen::Vector3d(5.0 * side, 0.0, z);
      line.normal_model = Eigen::Vector3d(side, 0.0, 0.0);
      const auto at_truth = camera.project(truth * line.position_model);
      const auto at_current = camera.project(current * line.position_model);
      line.geometry.centre = *at_current;
      line.geometry.normal = Eigen::Vector2d(side, 0.0);
      line.distribution.mean_px = line.geometry.normal.dot(*at_truth - *at_current);
      line.distribution.variance_px2 = 0.25;
      line.contour_probability = 1.0;
      lines.push_back(line);
    }
  }
  return lines;
}

Pose side_view() {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(-0.5 * M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();  // model z -> camera y
  T.translation() = Eigen::Vector3d(0.0, -60.0, 200.0);
  return T;
}

// `pose` moved by `d` in its own model frame.
Pose moved_in_model(const Pose& pose, const Eigen::Vector3d& d) {
  Pose out = pose;
  out.translation() += pose.linear() * d;
  return out;
}

// Model-frame offset of `a` from `b`.
Eigen::Vector3d offset(const Pose& a, const Pose& b) { return b.linear().transpose() * (a.translation() - b.translation()); }

Pose run_steps(const Camera& camera, const Pose& truth, Pose T, const TrackerConfig& config, const Pose* mount,
               const Pose* shake_centre = nullptr) {
  StepPrior prior;
  prior.prediction = T;
  prior.mount = mount;
  prior.shake_centre = shake_centre;
  for (int i = 0; i < 20; ++i) newton_step(camera, side_lines(camera, truth, T), config, prior, T);
  return T;
}

TEST(MountPrior, AnUnseenAxialOffsetGoesBackToTheMount) {
  const Camera camera = test_camera();
  const Pose truth = side_view();
  const Pose start = moved_in_model(truth, Eigen::Vector3d(0.0, 0.0, 3.0));
  TrackerConfig config;
  config.tukey_cutoff_sigmas = 0.0;  // the lines are exact; the robust weights are not under test
  const Pose without = run_steps(camera, truth, start, config, nullptr);
  config.mount_axial_weight = 200.0;
  const Pose with = run_steps(camera, truth, start, config, &truth);
  // The side lines cannot see z: without the prior 3 mm stay (only the Tikhonov damping acts).
  EXPECT_NEAR(offset(without, truth).z(), 3.0, 0.05);
  EXPECT_LT(std::abs(offset(with, truth).z()), 0.01) << "axial offset left with the mount prior";
}

TEST(MountPrior, DoesNotPullWhatTheLinesSee) {
  const Camera camera = test_camera();
  const Pose truth = side_view();
  // The mount is 2 mm off across the axis (x), which the lines see: they must win.
  const Pose mount = moved_in_model(truth, Eigen::Vector3d(2.0, 0.0, 0.0));
  TrackerConfig config;
  config.tukey_cutoff_sigmas = 0.0;  // a 2 mm offset is 10 sigma: Tukey's cut would drop every line
  config.mount_axial_weight = 200.0;
  const Pose T = run_steps(camera, truth, mount, config, &mount);
  EXPECT_LT(std::abs(offset(T, truth).x()), 0.01) << "the lines see x; the mount must not hold it";
}

// The shake prior holds all six degrees of freedom, in the camera's frame, with the default weights
// (the camera's ±0.5° and ±1 mm): what no line sees goes back to the mount...
TEST(ShakePrior, AnUnseenAxialOffsetGoesBackToTheMount) {
  const Camera camera = test_camera();
  const Pose truth = side_view();
  const Pose start = moved_in_model(truth, Eigen::Vector3d(0.0, 0.0, 3.0));
  TrackerConfig config;
  config.tukey_cutoff_sigmas = 0.0;
  ASSERT_GT(config.mount_shake_weight, 0.0) << "the shake prior is on by default";
  const Pose T = run_steps(camera, truth, start, config, nullptr, &truth);
  // Measured 0.046 mm after the 20 steps: each step's Tikhonov damping (2 px²/mm²) weighs as
  // much as the prior (2 / (1 mm)²), so each takes back about half of what is left.
  EXPECT_LT(offset(T, truth).norm(), 0.1) << "of the 3 mm along the axis, this much is left with the shake prior";
}

// ...and what the lines see is theirs: a mount 2 mm off across the axis moves the pose by the
// ratio of the prior's weight to the lines' (measured 0.006 mm), not by the offset.
TEST(ShakePrior, GivesWayToWhatTheLinesSee) {
  const Camera camera = test_camera();
  const Pose truth = side_view();
  const Pose mount = moved_in_model(truth, Eigen::Vector3d(2.0, 0.0, 0.0));
  TrackerConfig config;
  config.tukey_cutoff_sigmas = 0.0;
  const Pose T = run_steps(camera, truth, mount, config, nullptr, &mount);
  EXPECT_LT(std::abs(offset(T, truth).x()), 0.02) << "the lines see x; the shake prior must give way";
}

}  // namespace
