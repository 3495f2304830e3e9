#pragma once
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "ttool/core/camera.hpp"

namespace ttool::render {

// Camera rays of every pixel, computed once per camera through the exact inverse camera model
// (ttool::Camera::unproject), in camera axes (x right, y down, z forward).
//
// Sub-pixel rays for antialiasing use the pixel's local first-order model,
// ray(c + δ) ≈ normalise(r_c + M δ), with M the analytic derivative of the unit ray with respect
// to the pixel (the inverse of project's Jacobian on the tangent plane of r_c). Pixels whose
// footprint reaches the edge of the valid field fall back to unproject() per sample.
class RayTable {
 public:
  explicit RayTable(const Camera& camera);

  const Camera& camera() const { return camera_; }
  int width() const { return camera_.width(); }
  int height() const { return camera_.height(); }
  int valid_pixel_count() const { return valid_count_; }

  // True when the pixel centre lies in the camera's valid field; other pixels render black.
  bool valid(int x, int y) const { return kind_[index(x, y)] != Kind::outside; }
  Eigen::Vector3f centre_ray(int x, int y) const { return centre_[index(x, y)]; }

  // The unit ray through (x, y) + offset, offset in [-0.5, 0.5]²; nullopt outside the field.
  std::optional<Eigen::Vector3f> ray(int x, int y, const Eigen::Vector2d& offset) const;

 private:
  enum class Kind : unsigned char { outside, interior, boundary };
  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * camera_.width() + x; }

  Camera camera_;
  std::vector<Kind> kind_;
  std::vector<Eigen::Vector3f> centre_;
  std::vector<Eigen::Matrix<float, 3, 2>> derivative_;
  int valid_count_ = 0;
};

}  // namespace ttool::render
