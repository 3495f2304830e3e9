// Every pixel's ray in the board frame: where it meets the board plane and whether it crosses the
// capture volume. Exact through the lens distortion (Camera::unproject per pixel).
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>

#include "ttool/mesh/silhouette.hpp"

namespace ttool::mesh {

namespace {

// Slab test: does the ray origin + t * dir, t > 0, cross the box?
bool ray_crosses_box(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, const Eigen::AlignedBox3d& box) {
  double t_near = 0.0;
  double t_far = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 3; ++axis) {
    if (std::abs(dir[axis]) < 1e-15) {
      if (origin[axis] < box.min()[axis] || origin[axis] > box.max()[axis]) return false;
      continue;
    }
    double t0 = (box.min()[axis] - origin[axis]) / dir[axis];
    double t1 = (box.max()[axis] - origin[axis]) / dir[axis];
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
    if (t_near > t_far) return false;
  }
  return true;
}

}  // namespace

PixelRays trace_pixel_rays(const Camera& camera, const Eigen::Isometry3d& camera_from_world, const CaptureVolume& volume) {
  const int width = camera.width();
  const int height = camera.height();
  PixelRays rays;
  rays.board_xy.create(height, width, CV_32FC2);
  rays.in_volume.create(height, width, CV_8UC1);
  const Eigen::Isometry3d world_from_camera = camera_from_world.inverse();
  const Eigen::Vector3d origin = world_from_camera.translation();
  const Eigen::Matrix3d rotation = world_from_camera.linear();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  tbb::parallel_for(0, height, [&](int v) {
    auto* xy = rays.board_xy.ptr<cv::Vec2f>(v);
    auto* inside = rays.in_volume.ptr<std::uint8_t>(v);
    for (int u = 0; u < width; ++u) {
      xy[u] = cv::Vec2f(nan, nan);
      inside[u] = 0;
      const auto ray = camera.unproject(Eigen::Vector2d(u, v));
      if (!ray) continue;
      const Eigen::Vector3d dir = rotation * *ray;
      if (!volume.box_mm.isEmpty() && ray_crosses_box(origin, dir, volume.box_mm)) inside[u] = 255;
      // The plane z = 0 is hit in front of the camera only when the ray heads towards it.
      if (std::abs(dir.z()) > 1e-12) {
        const double t = -origin.z() / dir.z();
        if (t > 0.0) {
          const Eigen::Vector3d hit = origin + t * dir;
          xy[u] = cv::Vec2f(static_cast<float>(hit.x()), static_cast<float>(hit.y()));
        }
      }
    }
  });
  return rays;
}

CaptureVolume default_capture_volume(const BoardAppearance& board, double height_mm) {
  const double margin_mm = 2.0;
  CaptureVolume volume;
  const Eigen::Vector2d lo = board.page_mm.min() + Eigen::Vector2d::Constant(margin_mm);
  const Eigen::Vector2d hi = board.page_mm.max() - Eigen::Vector2d::Constant(margin_mm);
  // Up from just above the plane: the paper itself is never part of the object.
  volume.box_mm = Eigen::AlignedBox3d(Eigen::Vector3d(lo.x(), lo.y(), -height_mm), Eigen::Vector3d(hi.x(), hi.y(), -0.5));
  return volume;
}

}  // namespace ttool::mesh
