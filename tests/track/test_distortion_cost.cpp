// The camera's distortion is handled in the projection (ttool::Camera::project_with_jacobian).
// The alternative, undistorting every frame with maps computed once, is measured against it.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <chrono>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include "synthetic_scene.hpp"

namespace {

using namespace ttool;

TEST(DistortionCost, ProjectingThroughTheLensIsCheaperThanUndistortingFrames) {
  const Camera& camera = test::tracking_camera();
  const cv::Mat& frame = test::clean_frame();
  cv::Mat K(3, 3, CV_64F), map1, map2, undistorted;
  cv::eigen2cv(camera.K(), K);
  cv::initUndistortRectifyMap(K, camera.distortion(), cv::Mat(), K, frame.size(), CV_16SC2, map1, map2);
  cv::remap(frame, undistorted, map1, map2, cv::INTER_LINEAR);
  const int repeats = 10;
  auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < repeats; ++i) cv::remap(frame, undistorted, map1, map2, cv::INTER_LINEAR);
  const double remap_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / repeats;

  // One frame's projections: 200 contour points, 5 passes of 1 line build + 2 Newton steps, a
  // final pass for the score and one for the colour statistics.
  const auto& view = test::spade_bit_model().closest_view(Eigen::Vector3d::UnitX());
  const Pose pose = test::ground_truth_pose();
  const int per_frame = 200 * (5 * 3 + 2);
  double checksum = 0.0;
  t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < repeats; ++r) {
    for (int i = 0; i < per_frame; ++i) {
      const auto p = camera.project_with_jacobian(pose * view.points[static_cast<std::size_t>(i) % view.points.size()].position.cast<double>());
      if (p) checksum += p->pixel.x() + p->jacobian(0, 0);
    }
  }
  const double project_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / repeats;
  std::printf("[ metrics  ] per 1280x720 frame: remap %.3f ms vs %d distorted projections with Jacobian %.3f ms (checksum %.1f)\n",
              remap_ms, per_frame, project_ms, checksum);
  EXPECT_TRUE(std::isfinite(checksum));
  EXPECT_LT(project_ms, remap_ms);
}

}  // namespace
