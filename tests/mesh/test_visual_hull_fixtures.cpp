#include "test_visual_hull_fixtures.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace ttool::test {

namespace {

Eigen::Vector3d centre_of(const Eigen::Isometry3d& camera_from_world) { return camera_from_world.inverse().translation(); }

// The projected polygon of the solid, counter-clockwise in the image (y down).
std::vector<cv::Point2d> silhouette_polygon(const ConvexSolid& solid, const Camera& camera, const Eigen::Isometry3d& pose) {
  std::vector<cv::Point2f> projected;
  for (const Eigen::Vector3d& v : solid.vertices) {
    const auto pixel = camera.project(pose * v);
    projected.emplace_back(static_cast<float>(pixel->x()), static_cast<float>(pixel->y()));
  }
  std::vector<int> hull;
  cv::convexHull(projected, hull, false, false);
  // Recompute in double from the vertices: the float copy only picked the hull.
  std::vector<cv::Point2d> polygon;
  for (const int i : hull) {
    const auto pixel = camera.project(pose * solid.vertices[static_cast<std::size_t>(i)]);
    polygon.emplace_back(pixel->x(), pixel->y());
  }
  double area = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const auto& a = polygon[i];
    const auto& b = polygon[(i + 1) % polygon.size()];
    area += a.x * b.y - b.x * a.y;
  }
  if (area < 0.0) std::reverse(polygon.begin(), polygon.end());
  return polygon;
}

}  // namespace

ConvexSolid vertical_prism(int sides, double radius, double z_bottom, double z_top, const Eigen::Vector2d& centre) {
  ConvexSolid solid;
  for (const double z : {z_bottom, z_top}) {
    for (int s = 0; s < sides; ++s) {
      const double a = 2.0 * M_PI * s / sides;
      solid.vertices.emplace_back(centre.x() + radius * std::cos(a), centre.y() + radius * std::sin(a), z);
    }
  }
  return solid;
}

RingCameras capture_rings(const Eigen::Vector3d& target, double distance_mm, int width, int height, double focal_px,
                          const std::vector<double>& elevations_deg, int views_per_ring, unsigned seed) {
  RingCameras rings;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const double elevation_deg : elevations_deg) {
    const double offset = 2.0 * M_PI * unit(rng);
    for (int v = 0; v < views_per_ring; ++v) {
      const double azimuth = offset + 2.0 * M_PI * (v + 0.4 * (unit(rng) - 0.5)) / views_per_ring;
      const double elevation = elevation_deg * M_PI / 180.0;
      const Eigen::Vector3d eye = target + distance_mm * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                                                         std::cos(elevation) * std::sin(azimuth),
                                                                         -std::sin(elevation));
      const Eigen::Vector3d forward = (target - eye).normalized();
      const Eigen::Vector3d down = (Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ().dot(forward) * forward).normalized();
      const Eigen::Vector3d right = down.cross(forward);
      Eigen::Matrix3d world_from_camera;
      world_from_camera << right, down, forward;
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.linear() = world_from_camera.transpose();
      pose.translation() = -(world_from_camera.transpose() * eye);
      rings.camera_from_world.push_back(pose);
      rings.cameras.push_back(Camera::pinhole(width, height, focal_px, focal_px, 0.5 * (width - 1), 0.5 * (height - 1)));
    }
  }
  return rings;
}

cv::Mat convex_mask(const ConvexSolid& solid, const Camera& camera, const Eigen::Isometry3d& camera_from_world) {
  const std::vector<cv::Point2d> polygon = silhouette_polygon(solid, camera, camera_from_world);
  cv::Mat mask = cv::Mat::zeros(camera.height(), camera.width(), CV_8U);
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& p : polygon) {
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
  }
  for (int y = std::max(0, static_cast<int>(std::floor(y0))); y <= std::min(mask.rows - 1, static_cast<int>(std::ceil(y1))); ++y) {
    for (int x = std::max(0, static_cast<int>(std::floor(x0))); x <= std::min(mask.cols - 1, static_cast<int>(std::ceil(x1))); ++x) {
      bool inside = true;
      for (std::size_t i = 0; i < polygon.size() && inside; ++i) {
        const auto& a = polygon[i];
        const auto& b = polygon[(i + 1) % polygon.size()];
        inside = (b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x) >= 0.0;
      }
      if (inside) mask.at<std::uint8_t>(y, x) = 255;
    }
  }
  return mask;
}

ExactConvexHull::ExactConvexHull(const ConvexSolid& solid, const RingCameras& rings, const Eigen::AlignedBox3d& bounds) {
  for (std::size_t v = 0; v < rings.cameras.size(); ++v) {
    const Camera& camera = rings.cameras[v];
    const Eigen::Isometry3d& pose = rings.camera_from_world[v];
    const Eigen::Vector3d eye = centre_of(pose);
    const Eigen::Matrix3d world_from_camera = pose.linear().transpose();
    const std::vector<cv::Point2d> polygon = silhouette_polygon(solid, camera, pose);
    for (std::size_t i = 0; i < polygon.size(); ++i) {
      const auto& a = polygon[i];
      const auto& b = polygon[(i + 1) % polygon.size()];
      const Eigen::Vector3d ra = world_from_camera * *camera.unproject(Eigen::Vector2d(a.x, a.y));
      const Eigen::Vector3d rb = world_from_camera * *camera.unproject(Eigen::Vector2d(b.x, b.y));
      Eigen::Vector3d n = ra.cross(rb).normalized();
      // Orient outwards: the solid's centroid must be inside.
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      for (const auto& p : solid.vertices) centroid += p / static_cast<double>(solid.vertices.size());
      if (n.dot(centroid - eye) > 0.0) n = -n;
      normals_.push_back(n);
      offsets_.push_back(n.dot(eye));
    }
  }
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    n[a] = 1.0;
    normals_.push_back(n);
    offsets_.push_back(bounds.max()[a]);
    normals_.push_back(-n);
    offsets_.push_back(-bounds.min()[a]);
  }
}

double ExactConvexHull::signed_distance(const Eigen::Vector3d& p) const {
  double d = -1e300;
  for (std::size_t i = 0; i < normals_.size(); ++i) d = std::max(d, normals_[i].dot(p) - offsets_[i]);
  return d;
}

Eigen::Vector3d ExactConvexHull::normal_at(const Eigen::Vector3d& p) const {
  std::size_t best = 0;
  for (std::size_t i = 1; i < normals_.size(); ++i) {
    if (normals_[i].dot(p) - offsets_[i] > normals_[best].dot(p) - offsets_[best]) best = i;
  }
  return normals_[best];
}

Eigen::Vector3d ExactConvexHull::exit_point(const Eigen::Vector3d& inside_point, const Eigen::Vector3d& direction) const {
  double t = 1e300;
  for (std::size_t i = 0; i < normals_.size(); ++i) {
    const double along = normals_[i].dot(direction);
    if (along > 0.0) t = std::min(t, (offsets_[i] - normals_[i].dot(inside_point)) / along);
  }
  return inside_point + t * direction;
}

std::vector<mesh::HullView> hull_views(const ConvexSolid& solid, const RingCameras& rings) {
  std::vector<mesh::HullView> views;
  for (std::size_t v = 0; v < rings.cameras.size(); ++v) {
    mesh::HullView view{rings.cameras[v], rings.camera_from_world[v], convex_mask(solid, rings.cameras[v], rings.camera_from_world[v]), 1.0, cv::Mat()};
    views.push_back(view);
  }
  return views;
}

std::vector<mesh::HullView> hull_views(const std::vector<ConvexSolid>& solids, const RingCameras& rings) {
  std::vector<mesh::HullView> views = hull_views(solids.front(), rings);
  for (std::size_t s = 1; s < solids.size(); ++s) {
    for (std::size_t v = 0; v < views.size(); ++v) {
      views[v].mask |= convex_mask(solids[s], rings.cameras[v], rings.camera_from_world[v]);
    }
  }
  return views;
}

ConvexSolid box_solid(const Eigen::Vector3d& min, const Eigen::Vector3d& max) {
  ConvexSolid solid;
  for (int corner = 0; corner < 8; ++corner) {
    solid.vertices.emplace_back(corner & 1 ? max.x() : min.x(), corner & 2 ? max.y() : min.y(), corner & 4 ? max.z() : min.z());
  }
  return solid;
}

void bite_mask(cv::Mat& mask, int count, double r_min, double r_max, std::mt19937& rng) {
  std::vector<cv::Point> inside;
  cv::findNonZero(mask, inside);
  std::uniform_int_distribution<std::size_t> pick(0, inside.size() - 1);
  std::uniform_real_distribution<double> radius(r_min, r_max);
  for (int i = 0; i < count; ++i) cv::circle(mask, inside[pick(rng)], static_cast<int>(std::lround(radius(rng))), cv::Scalar(0), cv::FILLED);
}

PointErrors hull_errors(const std::vector<Eigen::Vector3d>& points, const ExactConvexHull& truth) {
  PointErrors e;
  std::vector<double> abs;
  abs.reserve(points.size());
  for (const auto& p : points) {
    const double d = truth.signed_distance(p);
    abs.push_back(std::abs(d));
    e.mean_abs += std::abs(d);
    e.most_inside = std::min(e.most_inside, d);
  }
  if (abs.empty()) return e;
  e.mean_abs /= static_cast<double>(abs.size());
  std::sort(abs.begin(), abs.end());
  e.p95_abs = abs[static_cast<std::size_t>(0.95 * static_cast<double>(abs.size() - 1))];
  e.max_abs = abs.back();
  return e;
}

}  // namespace ttool::test
