#pragma once
// Posed photos of known 3D points, made by projecting through a real lens model: the ground truth
// for triangulation and scale tests.
#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "ttool/core/camera.hpp"
#include "ttool/scale/similarity.hpp"
#include "ttool/scale/triangulate.hpp"

namespace ttool::scale::test {

// TTool's onboard camera (shared/data/ttool/calibration_orange_A_1280_720_r.yml): 1280x720,
// ~97 degrees across, strong barrel distortion.
inline Camera ttool_camera() {
  return Camera::radial_tangential(1280, 720, 5.6179718862595769e+02, 5.6146049053435411e+02, 6.4349424059711373e+02,
                                   3.4430617832682464e+02,
                                   {-2.4776321654659408e-01, 7.4589742789025762e-02, 2.0010415733276928e-04,
                                    2.3476155179987635e-04, -1.0510058960990047e-02});
}

struct SceneOptions {
  int views = 24;
  double min_distance_mm = 350, max_distance_mm = 550;
  double min_elevation_deg = 35, max_elevation_deg = 80;  // above the board plane
  double noise_px = 0.3;
  double gross_fraction = 0.02;  // observations moved 8 to 40 px
  std::uint64_t seed = 1;
};

struct Scene {
  std::vector<View> views;         // poses in the SfM frame
  Similarity board_to_sfm;         // the unknown similarity (mm -> SfM units)
  int observations = 0;
  int gross = 0;
};

// Cameras on a cap above the points' centre (on the -z side: the printed face of a board), each
// looking near the centre with a little roll. `points` are in mm in the board/world frame.
inline Scene make_scene(const std::map<int, Eigen::Vector3d>& points, const SceneOptions& o) {
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, o.noise_px);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& [id, p] : points) centre += p / static_cast<double>(points.size());
  Scene scene;
  Eigen::Vector3d axis(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
  scene.board_to_sfm.rotation = Eigen::AngleAxisd(0.4 + 2.0 * u(rng), axis.normalized()).toRotationMatrix();
  scene.board_to_sfm.scale = 1.0 / 273.4;  // 273.4 mm per SfM unit
  scene.board_to_sfm.translation = Eigen::Vector3d(1.7, -0.6, 3.1);
  const Camera camera = ttool_camera();
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  for (int v = 0; v < o.views; ++v) {
    const double distance = o.min_distance_mm + (o.max_distance_mm - o.min_distance_mm) * u(rng);
    const double elevation = (o.min_elevation_deg + (o.max_elevation_deg - o.min_elevation_deg) * u(rng)) * kDeg;
    const double azimuth = 2.0 * 3.14159265358979323846 * u(rng);
    const Eigen::Vector3d target = centre + Eigen::Vector3d(60 * (u(rng) - 0.5), 60 * (u(rng) - 0.5), 0);
    const Eigen::Vector3d C = target + distance * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                                                  std::cos(elevation) * std::sin(azimuth),
                                                                  -std::sin(elevation));
    const Eigen::Vector3d z = (target - C).normalized();
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d y = z.cross(x);
    Eigen::Matrix3d R;
    R.row(0) = x;
    R.row(1) = y;
    R.row(2) = z;
    R = Eigen::AngleAxisd(40 * kDeg * (u(rng) - 0.5), Eigen::Vector3d::UnitZ()).toRotationMatrix() * R;
    View view{"view" + std::to_string(v), camera, Eigen::Isometry3d::Identity(), {}};
    for (const auto& [id, p] : points) {
      const auto pixel = camera.project(R * (p - C));
      if (!pixel || pixel->x() < 5 || pixel->y() < 5 || pixel->x() > camera.width() - 6 || pixel->y() > camera.height() - 6) {
        continue;
      }
      Eigen::Vector2d observed = *pixel + Eigen::Vector2d(noise(rng), noise(rng));
      if (u(rng) < o.gross_fraction) {
        const double angle = 6.283185307179586 * u(rng);
        observed += (8.0 + 32.0 * u(rng)) * Eigen::Vector2d(std::cos(angle), std::sin(angle));
        ++scene.gross;
      }
      view.observations.push_back({id, observed});
      ++scene.observations;
    }
    // p_cam = R (X_board - C) with X_board = R_s^T (X_sfm - t) / s, and the camera frame in SfM
    // units is s times the metric one.
    const Similarity& s = scene.board_to_sfm;
    const Eigen::Matrix3d Rw = R * s.rotation.transpose();
    view.world_to_camera.linear() = Rw;
    view.world_to_camera.translation() = -Rw * s.translation - s.scale * (R * C);
    scene.views.push_back(view);
  }
  return scene;
}

}  // namespace ttool::scale::test
