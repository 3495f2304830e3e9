#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "ttool/core/camera.hpp"
#include "ttool/scale/detect.hpp"

// Board corners triangulated from several posed photos (poses and intrinsics from COLMAP).
// World units are the reconstruction's own (SfM units); nothing here assumes a scale.
namespace ttool::scale {

struct View {
  std::string name;                     // the image, for messages
  Camera camera;                        // intrinsics; unproject gives exact undistorted rays
  Eigen::Isometry3d world_to_camera = Eigen::Isometry3d::Identity();
  std::vector<CornerObservation> observations;
};

struct TriangulationOptions {
  double max_reprojection_px = 2.0;  // an observation further than this from the solution is dropped
  // A second pass tightens the gate to this many robust sigmas of the first pass's residuals
  // (never below min_gate_px): a corner the tool half hides snaps a few px off, well inside 2 px
  // of a noisy solution but far outside the 0.1 px that clean corners reach. 0 disables it.
  double adaptive_gate_sigmas = 4.0;
  double min_gate_px = 0.3;
  double min_ray_angle_deg = 2.0;    // the widest angle between the rays of a point
  int min_views = 2;
  int max_iterations = 30;           // Levenberg–Marquardt iterations per solve
};

struct TriangulatedPoint {
  int id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  // (J^T J)^-1 of the reprojection residuals at the solution, in world units^2 per px^2:
  // multiply by the pixel noise variance for the position covariance.
  Eigen::Matrix3d covariance_per_px2 = Eigen::Matrix3d::Zero();
  int views_used = 0;
  int views_rejected = 0;      // observations dropped by the reprojection gate
  double rms_px = 0.0;         // reprojection RMS over the views used
  double sum_squared_px = 0.0; // sum of squared residuals (for a pooled noise estimate)
  double ray_angle_deg = 0.0;  // the widest angle between two of its rays
};

struct Triangulation {
  std::vector<TriangulatedPoint> points;  // by id
  int ids_observed = 0;        // distinct ids in the views
  int ids_single_view = 0;     // seen in fewer than min_views views
  int ids_narrow = 0;          // rays too close to parallel
  int ids_gated = 0;           // too few views left after the reprojection gate
  // Pixel noise pooled over every point: sqrt(sum r^2 / (observations*2 - points*3)); 0 when there
  // are no degrees of freedom.
  double pooled_sigma_px = 0.0;
  int pooled_dof = 0;
  double gate_px = 0.0;        // the gate the final pass used
};

// Every id seen in at least min_views views: a linear solution (least squares midpoint of the
// undistorted rays), refined by Levenberg–Marquardt on the reprojection error through each
// view's real camera model, then gated by reprojection error and solved again until no
// observation is dropped; then once more with the adaptive gate.
Triangulation triangulate(const std::vector<View>& views, const TriangulationOptions& options = {});

// The observations of marker centres (id 20000 + m) in each view: the intersection of the marker
// quad's diagonals, taken on undistorted rays (where it is the image of the square's centre
// under any perspective), mapped back to a pixel. Markers need all 4 corners in a view.
std::vector<CornerObservation> marker_centre_observations(const View& view);

}  // namespace ttool::scale
