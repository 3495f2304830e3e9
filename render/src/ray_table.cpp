#include "ttool/render/ray_table.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/LU>

namespace ttool::render {
namespace {

// Largest error, in pixels, the first-order sub-pixel ray model may make at a pixel's corners.
constexpr double kModelTolerancePx = 0.01;

// d(unit ray)/d(pixel): the 3×2 M with P M = I (P = d pixel / d point at the ray) and r·M = 0.
std::optional<Eigen::Matrix<double, 3, 2>> ray_derivative(const Camera& camera, const Eigen::Vector3d& ray) {
  const auto projection = camera.project_with_jacobian(ray);
  if (!projection) return std::nullopt;
  Eigen::Matrix3d a;
  a.topRows<2>() = projection->jacobian;
  a.row(2) = ray.transpose();
  Eigen::FullPivLU<Eigen::Matrix3d> lu(a);
  if (!lu.isInvertible()) return std::nullopt;
  const Eigen::Matrix3d inverse = lu.inverse();
  return Eigen::Matrix<double, 3, 2>(inverse.leftCols<2>());
}

}  // namespace

RayTable::RayTable(const Camera& camera) : camera_(camera) {
  const int w = camera.width();
  const int h = camera.height();
  const std::size_t n = static_cast<std::size_t>(w) * h;
  kind_.assign(n, Kind::outside);
  centre_.assign(n, Eigen::Vector3f::Zero());
  derivative_.assign(n, Eigen::Matrix<float, 3, 2>::Zero());
  // Exact rays through the pixel corners, shared by the four pixels around each.
  const int cw = w + 1;
  std::vector<Eigen::Vector3d> corners(static_cast<std::size_t>(cw) * (h + 1), Eigen::Vector3d::Zero());
  std::vector<unsigned char> corner_valid(corners.size(), 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, h + 1), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y) {
      for (int x = 0; x <= w; ++x) {
        const auto ray = camera.unproject(Eigen::Vector2d(x - 0.5, y - 0.5));
        if (!ray) continue;
        const std::size_t i = static_cast<std::size_t>(y) * cw + x;
        corners[i] = *ray;
        corner_valid[i] = 1;
      }
    }
  });
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y) {
      for (int x = 0; x < w; ++x) {
        const std::size_t i = index(x, y);
        const auto centre = camera.unproject(Eigen::Vector2d(x, y));
        if (!centre) continue;
        centre_[i] = centre->cast<float>();
        const auto derivative = ray_derivative(camera, *centre);
        bool interior = derivative.has_value();
        // The first-order model serves the pixel only if it reproduces all four corners; near
        // the edge of the valid field the lens mapping bends too fast for it.
        for (int corner = 0; corner < 4 && interior; ++corner) {
          const int dx = corner & 1;
          const int dy = corner >> 1;
          const std::size_t c = static_cast<std::size_t>(y + dy) * cw + (x + dx);
          if (!corner_valid[c]) {
            interior = false;
            break;
          }
          const Eigen::Vector2d offset(dx - 0.5, dy - 0.5);
          const Eigen::Vector3d model = (*centre + *derivative * offset).normalized();
          // Angular distance to the exact corner ray, converted to pixels with the local scale.
          const double scale = derivative->col(0).norm() + derivative->col(1).norm();
          interior = (model - corners[c]).norm() < 0.5 * scale * kModelTolerancePx;
        }
        if (interior) {
          derivative_[i] = derivative->cast<float>();
          kind_[i] = Kind::interior;
        } else {
          kind_[i] = Kind::boundary;
        }
      }
    }
  });
  for (const Kind k : kind_) valid_count_ += k != Kind::outside ? 1 : 0;
}

std::optional<Eigen::Vector3f> RayTable::ray(int x, int y, const Eigen::Vector2d& offset) const {
  const std::size_t i = index(x, y);
  switch (kind_[i]) {
    case Kind::outside:
      return std::nullopt;
    case Kind::interior:
      return (centre_[i] + derivative_[i] * offset.cast<float>()).normalized();
    case Kind::boundary:
      break;
  }
  const auto exact = camera_.unproject(Eigen::Vector2d(x + offset.x(), y + offset.y()));
  if (!exact) return std::nullopt;
  return exact->cast<float>();
}

}  // namespace ttool::render
