#pragma once
// What the synthetic board scenes of the scan tests share: a 7 x 9 ChArUco board of 30 mm
// squares and a camera aimed at a point (OpenCV axes, y roughly down the board's y).
#include <Eigen/Geometry>

#include "ttool/scale/board.hpp"

namespace ttool::test {

inline scale::Board charuco_7x9_board() {
  scale::BoardSpec s;
  s.layout = scale::BoardLayout::Charuco;
  s.rows = 7;
  s.cols = 9;
  s.square_mm = 30;
  s.marker_mm = 22;
  return scale::make_board(s);
}

// camera_from_world of a camera at `eye` looking at `target`.
inline Eigen::Isometry3d camera_looking_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = Eigen::Vector3d::UnitY().cross(z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d world_from_cam;
  world_from_cam << x, y, z;
  Eigen::Isometry3d cam_from_world = Eigen::Isometry3d::Identity();
  cam_from_world.linear() = world_from_cam.transpose();
  cam_from_world.translation() = -world_from_cam.transpose() * eye;
  return cam_from_world;
}

}  // namespace ttool::test
