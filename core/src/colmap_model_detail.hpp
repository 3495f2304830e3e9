#pragma once
// Pieces shared by the text and binary COLMAP model readers and writers. Private to ttool_core.
#include <Eigen/Geometry>
#include <array>

namespace ttool::colmap_detail {

// COLMAP puts the centre of the top-left pixel at (0.5, 0.5), ttool at (0, 0).
constexpr double kPixelOffset = 0.5;

// COLMAP's qvec (w, x, y, z) of the world-to-camera rotation, with w >= 0 so that one rotation
// always gives the same bytes.
inline std::array<double, 4> qvec_of(const Eigen::Matrix3d& rotation) {
  Eigen::Quaterniond q(rotation);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return {q.w(), q.x(), q.y(), q.z()};
}

inline Eigen::Isometry3d pose_of(const std::array<double, 4>& qvec, const Eigen::Vector3d& tvec) {
  Eigen::Quaterniond q(qvec[0], qvec[1], qvec[2], qvec[3]);
  q.normalize();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.toRotationMatrix();
  pose.translation() = tvec;
  return pose;
}

}  // namespace ttool::colmap_detail
