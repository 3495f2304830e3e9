#pragma once
// Synthetic photos for the silhouette tests, drawn independently of the segmenter: a checker
// "print" warped onto the image by the board homography of a pinhole camera (cv::warpPerspective),
// and an upright cylinder drawn by exact ray–cylinder intersection.
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "ttool/core/camera.hpp"
#include "ttool/mesh/silhouette.hpp"

namespace ttool::test {

struct SyntheticScene {
  Camera camera = Camera::pinhole(320, 240, 300.0, 300.0, 159.5, 119.5);
  Eigen::Isometry3d camera_from_world = Eigen::Isometry3d::Identity();
  mesh::BoardAppearance board;
  cv::Mat photo;  // CV_8UC3
  cv::Mat truth;  // CV_8UC1, 255 on the cylinder
};

// A 6 x 8 checker of 20 mm squares with a 10 mm margin, at 5 px/mm; the board centre is (60, 80).
mesh::BoardAppearance checker_board();
// A camera `distance_mm` from the board centre at `elevation_deg` above the plane, looking at a
// point 30 mm above the centre.
Eigen::Isometry3d camera_looking_at_board(double elevation_deg, double azimuth_deg, double distance_mm);
// The board photographed with paper at `white` and ink at `black` (grey levels) on a table of
// colour `table_bgr`; with a cylinder of `radius_mm` x `height_mm` standing at the board centre
// when radius_mm > 0 (its colour varies along its height, as a metal's reflections do).
// A shadow falls on the board plane inside `shadow_mm` (board x, y): the light there is scaled by
// `shadow_factor`, the same board points in every photo, as a shadow cast by a fixed lamp is.
SyntheticScene photograph(const Eigen::Isometry3d& camera_from_world, double radius_mm, double height_mm,
                          double white = 230.0, double black = 30.0, cv::Vec3b table_bgr = {60, 110, 150},
                          const Eigen::AlignedBox2d& shadow_mm = Eigen::AlignedBox2d(), double shadow_factor = 0.5);

double iou(const cv::Mat& a, const cv::Mat& b);

}  // namespace ttool::test
