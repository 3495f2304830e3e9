// Silhouette IoU of two meshes over random views in the tracker's working range (docs/wrap.md).
#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "surface_samples.hpp"
#include "ttool/core/error.hpp"
#include "ttool/mesh/mesh_compare.hpp"

namespace ttool::mesh {

namespace {

constexpr double kTrackerSphereMm = 250.0;  // ViewpointModelOptions: max(250 mm, 1.5 x bounding radius)
constexpr double kTrackerSpherePerRadius = 1.5;
constexpr double kFarPerNear = 1.6;
constexpr double kFillOfHalfField = 0.9;

using Mask = std::vector<std::uint8_t>;

// Sets every pixel whose centre lies inside a projected triangle (edge functions, both windings,
// edges inclusive): exact point sampling, unlike a line-drawing polygon fill that grows every
// silhouette by about half a pixel.
void rasterise(const TriangleMesh& mesh, const Eigen::Isometry3d& camera_from_model, const Camera& camera, Mask& mask) {
  const int w = camera.width(), h = camera.height();
  std::vector<std::optional<Eigen::Vector2d>> pixels(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) pixels[i] = camera.project(camera_from_model * mesh.vertices[i]);
  for (const auto& f : mesh.faces) {
    const auto& pa = pixels[f[0]];
    const auto& pb = pixels[f[1]];
    const auto& pc = pixels[f[2]];
    if (!pa || !pb || !pc) continue;
    const Eigen::Vector2d a = *pa, b = *pb, c = *pc;
    const double area = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    if (area == 0.0) continue;
    const int x0 = std::max(0, static_cast<int>(std::ceil(std::min({a.x(), b.x(), c.x()}))));
    const int x1 = std::min(w - 1, static_cast<int>(std::floor(std::max({a.x(), b.x(), c.x()}))));
    const int y0 = std::max(0, static_cast<int>(std::ceil(std::min({a.y(), b.y(), c.y()}))));
    const int y1 = std::min(h - 1, static_cast<int>(std::floor(std::max({a.y(), b.y(), c.y()}))));
    const double sign = area > 0.0 ? 1.0 : -1.0;
    auto edge = [sign](const Eigen::Vector2d& p, const Eigen::Vector2d& q, double x, double y) {
      return sign * ((q.x() - p.x()) * (y - p.y()) - (q.y() - p.y()) * (x - p.x()));
    };
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        if (edge(a, b, x, y) >= 0.0 && edge(b, c, x, y) >= 0.0 && edge(c, a, x, y) >= 0.0) {
          mask[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] = 1;
        }
      }
    }
  }
}

Eigen::Quaterniond uniform_rotation(compare_detail::UnitRandom& random) {
  // Shoemake's method: uniform on SO(3).
  const double u1 = random.next(), u2 = random.next(), u3 = random.next();
  const double two_pi = 2.0 * M_PI;
  return Eigen::Quaterniond(std::sqrt(1.0 - u1) * std::sin(two_pi * u2), std::sqrt(1.0 - u1) * std::cos(two_pi * u2),
                            std::sqrt(u1) * std::sin(two_pi * u3), std::sqrt(u1) * std::cos(two_pi * u3));
}

}  // namespace

SilhouetteIoU silhouette_iou(const TriangleMesh& a, const TriangleMesh& b, const Camera& camera, int views,
                             std::uint64_t seed) {
  if (views < 1) throw Error(fmt::format("silhouette IoU: views is {}; ask for at least one view.", views));
  if (a.faces.empty() || b.faces.empty()) throw Error("silhouette IoU: a mesh has no faces; give two closed models.");

  Eigen::Vector3d lo = b.vertices.front(), hi = lo;
  for (const auto& v : b.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  double radius = 0.0;
  for (const auto* mesh : {&a, &b}) {
    for (const auto& v : mesh->vertices) radius = std::max(radius, (v - centre).norm());
  }
  const double half_field = std::min(std::atan2(0.5 * camera.width(), camera.fx()), std::atan2(0.5 * camera.height(), camera.fy()));
  const double fill_distance = radius / std::sin(kFillOfHalfField * half_field);
  const double near = std::max({kTrackerSphereMm, kTrackerSpherePerRadius * radius, fill_distance});

  compare_detail::UnitRandom random(seed);
  SilhouetteIoU result;
  result.min = 1.0;
  double sum = 0.0;
  const std::size_t pixels = static_cast<std::size_t>(camera.width()) * static_cast<std::size_t>(camera.height());
  Mask mask_a(pixels), mask_b(pixels);
  for (int view = 0; view < views; ++view) {
    const Eigen::Quaterniond rotation = uniform_rotation(random);
    const double distance = near * (1.0 + (kFarPerNear - 1.0) * random.next());
    // The bounding sphere's angular radius; the centre may wander by what is left of the field.
    const double slack = std::max(0.0, half_field - std::asin(std::min(1.0, radius / distance)));
    const double ax = (2.0 * random.next() - 1.0) * slack, ay = (2.0 * random.next() - 1.0) * slack;
    const Eigen::Vector3d direction = Eigen::Vector3d(std::tan(ax), std::tan(ay), 1.0).normalized();
    Eigen::Isometry3d camera_from_model = Eigen::Isometry3d::Identity();
    camera_from_model.linear() = rotation.toRotationMatrix();
    camera_from_model.translation() = distance * direction - camera_from_model.linear() * centre;

    std::fill(mask_a.begin(), mask_a.end(), 0);
    std::fill(mask_b.begin(), mask_b.end(), 0);
    rasterise(a, camera_from_model, camera, mask_a);
    rasterise(b, camera_from_model, camera, mask_b);
    std::size_t both = 0, either = 0;
    for (std::size_t i = 0; i < pixels; ++i) {
      both += mask_a[i] & mask_b[i];
      either += mask_a[i] | mask_b[i];
    }
    const double iou = either > 0 ? static_cast<double>(both) / static_cast<double>(either) : 1.0;
    sum += iou;
    result.min = std::min(result.min, iou);
  }
  result.views = views;
  result.mean = sum / views;
  return result;
}

}  // namespace ttool::mesh
