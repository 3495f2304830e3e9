#pragma once
// Convex polyhedra seen by synthetic pinhole cameras on capture-like rings, with exact masks and
// the exact visual hull of those masks' polygons: the ground truth the carving is measured against.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "ttool/mesh/visual_hull.hpp"

namespace ttool::test {

struct ConvexSolid {
  std::vector<Eigen::Vector3d> vertices;
};

// A prism with a regular `sides`-gon cross-section (circumradius r) standing on the board
// between heights z_bottom and z_top (z < 0 above the board), one vertex towards +x.
ConvexSolid vertical_prism(int sides, double radius, double z_bottom, double z_top, const Eigen::Vector2d& centre);

// Cameras on rings round `target`, looking at it, the image's y pointing down the board's -z up.
struct RingCameras {
  std::vector<Camera> cameras;
  std::vector<Eigen::Isometry3d> camera_from_world;
};
RingCameras capture_rings(const Eigen::Vector3d& target, double distance_mm, int width, int height, double focal_px,
                          const std::vector<double>& elevations_deg, int views_per_ring, unsigned seed);

// The silhouette of a convex solid: 255 where the pixel centre lies inside the projected polygon.
cv::Mat convex_mask(const ConvexSolid& solid, const Camera& camera, const Eigen::Isometry3d& camera_from_world);

// The exact visual hull of the views' silhouette polygons, clipped to `bounds`, as half-spaces.
class ExactConvexHull {
 public:
  ExactConvexHull(const ConvexSolid& solid, const RingCameras& rings, const Eigen::AlignedBox3d& bounds);
  // Max over the half-spaces of the signed distance: exactly minus the distance to the boundary
  // inside, and a lower bound of the distance outside.
  double signed_distance(const Eigen::Vector3d& p) const;
  // The outward normal of the half-space that bounds the hull nearest `p`.
  Eigen::Vector3d normal_at(const Eigen::Vector3d& p) const;
  // Where the ray from `inside_point` along `direction` leaves the hull.
  Eigen::Vector3d exit_point(const Eigen::Vector3d& inside_point, const Eigen::Vector3d& direction) const;

 private:
  std::vector<Eigen::Vector3d> normals_;
  std::vector<double> offsets_;  // n·p <= offset inside
};

std::vector<mesh::HullView> hull_views(const ConvexSolid& solid, const RingCameras& rings);
// Views of several solids at once: each mask is the union of their silhouettes.
std::vector<mesh::HullView> hull_views(const std::vector<ConvexSolid>& solids, const RingCameras& rings);
// An axis-aligned box as a convex solid.
ConvexSolid box_solid(const Eigen::Vector3d& min, const Eigen::Vector3d& max);

// Cuts `count` filled discs of radius in [r_min, r_max] px out of the mask, centred on mask pixels.
void bite_mask(cv::Mat& mask, int count, double r_min, double r_max, std::mt19937& rng);

struct PointErrors {
  double mean_abs = 0.0;
  double p95_abs = 0.0;
  double max_abs = 0.0;
  double most_inside = 0.0;  // the most negative signed distance (how deep the hull was eaten)
};
PointErrors hull_errors(const std::vector<Eigen::Vector3d>& points, const ExactConvexHull& truth);

}  // namespace ttool::test
