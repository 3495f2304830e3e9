// End to end: small glowing spheres at known 3D points, rendered through each camera model,
// must appear where the core camera model projects them.
//
// Reference: the sphere's silhouette (the circle where rays from the camera centre graze it),
// projected point by point with Camera::project, as a 720-gon; its area centroid. Rendered:
// the centroid of the per-pixel coverage (the sphere emits radiance 1 against a black
// environment, so a pixel's value is the fraction of its 256 sub-pixel samples that hit it).
// Coverage is quantised to 1/256 per edge pixel and the sub-pixel rays use the first-order ray
// model, both worth well under 0.01 px on the centroid; the tolerance is 0.05 px. The
// pixel-centre instance mask is a binary sampling of a ~5 px radius disc: its centroid is only
// good to about a tenth of a pixel, tolerance 0.25 px.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include "render_fixtures.hpp"
#include "test_data.hpp"
#include "ttool/render/render.hpp"

namespace ttool::render {
namespace {

struct Target {
  Eigen::Vector3d centre;  // camera frame, mm
  double radius;           // mm
  std::uint16_t id;
};

Eigen::Vector2d silhouette_centroid(const Camera& camera, const Target& t) {
  const double d = t.centre.norm();
  const Eigen::Vector3d axis = t.centre / d;
  const Eigen::Vector3d circle_centre = t.centre * (1.0 - t.radius * t.radius / (d * d));
  const double circle_radius = t.radius * std::sqrt(1.0 - t.radius * t.radius / (d * d));
  const Eigen::Vector3d e1 = axis.unitOrthogonal();
  const Eigen::Vector3d e2 = axis.cross(e1);
  constexpr int kPoints = 720;
  std::vector<Eigen::Vector2d> polygon;
  for (int i = 0; i < kPoints; ++i) {
    const double a = 2.0 * M_PI * i / kPoints;
    const auto p = camera.project(circle_centre + circle_radius * (std::cos(a) * e1 + std::sin(a) * e2));
    EXPECT_TRUE(p.has_value());
    if (p) polygon.push_back(*p);
  }
  double area = 0.0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& p = polygon[i];
    const Eigen::Vector2d& q = polygon[(i + 1) % polygon.size()];
    const double cross = p.x() * q.y() - q.x() * p.y();
    area += cross;
    c += (p + q) * cross;
  }
  return c / (3.0 * area);
}

// Ray–sphere distance along the unit ray `dir` from the origin; <0 for a miss.
double sphere_distance(const Eigen::Vector3d& dir, const Target& t) {
  const double b = dir.dot(t.centre);
  const double disc = b * b - (t.centre.squaredNorm() - t.radius * t.radius);
  return disc < 0.0 ? -1.0 : b - std::sqrt(disc);
}

// Renders each sphere through a 48 × 48 crop of the camera around its projection (the same lens
// with the principal point shifted, Camera::cropped), so even the 1280 × 720 camera stays fast.
void check_camera(const Camera& full_camera, const std::vector<Target>& targets, const char* name) {
  for (const auto& t : targets) {
    const auto full_projection = full_camera.project(t.centre);
    ASSERT_TRUE(full_projection.has_value());
    constexpr int kWindow = 48;
    const int x0 =
        std::clamp(static_cast<int>(std::lround(full_projection->x())) - kWindow / 2, 0, full_camera.width() - kWindow);
    const int y0 = std::clamp(static_cast<int>(std::lround(full_projection->y())) - kWindow / 2, 0,
                              full_camera.height() - kWindow);
    const Camera camera = full_camera.cropped(x0, y0, kWindow, kWindow);
    Scene scene = test::empty_scene(0.0f);
    scene.objects.push_back(
        test::object_at(make_sphere(t.radius, 96, 48), t.centre, Emitter{{1.0f, 1.0f, 1.0f}}, t.id));
    RenderOptions options;
    options.samples_per_pixel = 256;
    const RenderOutput out = render_image(scene, camera, 11, options);
    const auto projected = camera.project(t.centre);
    ASSERT_TRUE(projected.has_value());
    const Eigen::Vector2d reference = silhouette_centroid(camera, t);
    double coverage_sum = 0.0;
    Eigen::Vector2d coverage_centroid = Eigen::Vector2d::Zero();
    double mask_sum = 0.0;
    Eigen::Vector2d mask_centroid = Eigen::Vector2d::Zero();
    for (int y = 0; y < camera.height(); ++y) {
      for (int x = 0; x < camera.width(); ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * camera.width() + x;
        const double coverage = out.rgb[i * 3 + 1];
        coverage_sum += coverage;
        coverage_centroid += coverage * Eigen::Vector2d(x, y);
        if (out.instance_mask[i] == t.id) {
          mask_sum += 1.0;
          mask_centroid += Eigen::Vector2d(x, y);
          // Depth of the pixel-centre ray against the exact sphere (the mesh is a 96 × 48 UV
          // sphere inscribed in it).
          const auto ray = camera.unproject(Eigen::Vector2d(x, y));
          ASSERT_TRUE(ray.has_value());
          const double expected = sphere_distance(*ray, t);
          if (expected > 0.0) {
            // Facets lie up to a sagitta inside the sphere, which a ray at incidence angle i
            // sees stretched by 1 / cos i; silhouette pixels (cos i < 0.3) are left out.
            const Eigen::Vector3d normal = (*ray * expected - t.centre).normalized();
            const double cos_incidence = -normal.dot(*ray);
            const double sagitta = t.radius * (1.0 - std::cos(M_PI / 48.0));
            if (cos_incidence > 0.3) {
              EXPECT_NEAR(out.depth_ray[i], expected + 0.5 * sagitta / cos_incidence,
                          0.5 * sagitta / cos_incidence + 2e-3)
                  << name << " pixel " << x << "," << y;
            }
            EXPECT_NEAR(out.depth_z[i], out.depth_ray[i] * ray->z(), 1e-3);
          }
        }
      }
    }
    ASSERT_GT(coverage_sum, 10.0) << name << ": the sphere is not visible";
    coverage_centroid /= coverage_sum;
    mask_centroid /= mask_sum;
    const double coverage_error = (coverage_centroid - reference).norm();
    const double mask_error = (mask_centroid - reference).norm();
    std::cout << name << " sphere " << t.id << " at " << (reference + Eigen::Vector2d(x0, y0)).transpose()
              << ": footprint " << coverage_sum << " px, coverage centroid error " << coverage_error
              << " px, mask centroid error " << mask_error << " px, |projected centre - silhouette centroid| "
              << (*projected - reference).norm() << " px\n";
    EXPECT_LT(coverage_error, 0.05) << name << " sphere " << t.id;
    EXPECT_LT(mask_error, 0.25) << name << " sphere " << t.id;
  }
}

// Spheres on rays at increasing field angles, ~5 px in radius.
std::vector<Target> targets_for(const Camera& camera, const std::vector<Eigen::Vector2d>& pixels) {
  std::vector<Target> targets;
  std::uint16_t id = 1;
  for (const auto& p : pixels) {
    const auto ray = camera.unproject(p);
    EXPECT_TRUE(ray.has_value());
    const double distance = 200.0;
    targets.push_back({*ray * distance, 5.0 * distance / camera.fx(), id++});
  }
  return targets;
}

TEST(ProjectionRender, PinholeSpheresLandOnTheirProjection) {
  const Camera camera = Camera::pinhole(320, 240, 260.0, 262.0, 161.3, 118.9);
  check_camera(camera, targets_for(camera, {{160.4, 120.2}, {40.7, 30.1}, {290.2, 200.6}}), "pinhole");
}

TEST(ProjectionRender, RealTtoolCameraSpheresLandOnTheirProjection) {
  TTOOL_REAL_DATA_OR_SKIP(data);
  const Camera camera = test::ttool_camera(data);
  check_camera(camera, targets_for(camera, {{640.3, 360.7}, {120.2, 80.4}, {1180.6, 650.1}, {900.5, 200.2}}),
               "ttool-radtan");
}

TEST(ProjectionRender, SyntheticFisheyeSpheresLandOnTheirProjection) {
  const Camera camera = test::synthetic_fisheye();
  check_camera(camera, targets_for(camera, {{160.2, 120.3}, {40.4, 120.8}, {280.6, 60.1}, {200.3, 215.7}}), "fisheye");
}

}  // namespace
}  // namespace ttool::render
