// Bundle adjustment against the printed board: cameras a few mm off (as SfM leaves them on a weakly
// textured scene) come back to the truth, and the scale is the board's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "board_fixtures.hpp"
#include "synthetic_scene.hpp"
#include "ttool/core/error.hpp"
#include "ttool/scale/board_bundle.hpp"

namespace ttool::scale {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Truth {
  SparseModel model;  // exact poses and points, board frame, mm
  std::map<int, std::vector<CornerObservation>> corners;
  std::map<int, Eigen::Vector3d> board_points;
};

// 24 cameras on a cap over a 7x5 ChArUco board, 400 scene points above and around it; pixel noise
// 0.3 px on everything and 2 % gross outliers on the SfM observations.
Truth make_truth(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.3);
  const Board board = make_board(test::spec_of(BoardLayout::Charuco, 7, 5, 36, 27));
  Truth t;
  for (const BoardPoint& c : board.chessboard_corners) t.board_points[c.id] = c.position_mm;
  const Eigen::Vector3d centre(90, 126, 0);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 400; ++i) {
    points.emplace_back(centre + Eigen::Vector3d(400 * (u(rng) - 0.5), 400 * (u(rng) - 0.5), -120 * u(rng)));
  }
  const Camera camera = test::ttool_camera().cropped(160, 0, 960, 720).resized(640, 480);
  t.model.cameras.emplace(1, camera);
  for (int v = 0; v < 24; ++v) {
    const double elevation = (25 + 20 * (v % 3)) * kPi / 180;
    const double azimuth = 2 * kPi * v / 24.0;
    const Eigen::Vector3d C = centre + 420 * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                                             std::cos(elevation) * std::sin(azimuth), -std::sin(elevation));
    const Eigen::Vector3d z = (centre - C).normalized();
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
    Eigen::Matrix3d R;
    R.row(0) = x;
    R.row(1) = z.cross(x);
    R.row(2) = z;
    ColmapImage image;
    image.image_id = v + 1;
    image.camera_id = 1;
    image.name = "view" + std::to_string(v);
    image.camera_from_world.linear() = R;
    image.camera_from_world.translation() = -R * C;
    for (const auto& [id, p] : t.board_points) {
      const auto px = camera.project(image.camera_from_world * p);
      if (px && camera.contains(*px)) t.corners[image.image_id].push_back({id, *px + Eigen::Vector2d(noise(rng), noise(rng))});
    }
    t.model.images.emplace(image.image_id, image);
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    ColmapPoint point;
    point.point3d_id = static_cast<std::int64_t>(i + 1);
    point.position = points[i];
    for (auto& [id, image] : t.model.images) {
      const Eigen::Vector3d pc = image.camera_from_world * points[i];
      const auto px = camera.project(pc);
      if (pc.z() <= 0 || !px || !camera.contains(*px)) continue;
      Eigen::Vector2d observed = *px + Eigen::Vector2d(noise(rng), noise(rng));
      if (u(rng) < 0.02) observed += Eigen::Vector2d(15 * u(rng) + 5, 15 * u(rng) + 5);
      point.track.push_back({id, static_cast<int>(image.keypoints.size())});
      image.keypoints.push_back(observed);
      image.point3d_ids.push_back(point.point3d_id);
    }
    if (point.track.size() >= 2) t.model.points.emplace(point.point3d_id, point);
  }
  return t;
}

double mean_centre_error(const SparseModel& a, const SparseModel& b) {
  double sum = 0.0;
  for (const auto& [id, image] : a.images) sum += (image.centre() - b.images.at(id).centre()).norm();
  return sum / static_cast<double>(a.images.size());
}

TEST(BoardBundle, CamerasAFewMillimetresOffReturnToTheTruth) {
  const Truth truth = make_truth(3);
  SparseModel model = truth.model;
  // SfM's kind of error: every pose and point off by a smooth distortion of the scene (here a
  // 0.6 % stretch along x plus 1.5 mm and 0.3 degrees of noise per camera).
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n(0.0, 1.0);
  for (auto& [id, image] : model.images) {
    Eigen::Vector3d C = image.centre();
    C.x() *= 1.006;
    C += 1.5 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    const Eigen::Matrix3d dR =
        Eigen::AngleAxisd(0.3 * kPi / 180 * n(rng), Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized()).toRotationMatrix();
    const Eigen::Matrix3d R = image.camera_from_world.linear() * dR;
    image.camera_from_world.linear() = R;
    image.camera_from_world.translation() = -R * C;
  }
  for (auto& [id, point] : model.points) point.position.x() *= 1.006;
  const double before = mean_centre_error(model, truth.model);
  const BoardBundleReport r = refine_with_board(model, truth.corners, truth.board_points);
  const double after = mean_centre_error(model, truth.model);
  std::printf("[ measured ] %d images, %d points (%d obs), %d board obs: camera centres %.3f -> %.3f mm; board %.3f -> "
              "%.3f px RMS, points %.3f -> %.3f px; %d dropped; %d iterations\n",
              r.images, r.points, r.point_observations, r.board_observations, before, after, r.board_rms_px_before,
              r.board_rms_px_after, r.point_rms_px_before, r.point_rms_px_after, r.observations_dropped, r.iterations);
  EXPECT_GT(before, 2.0);
  EXPECT_LT(after, 0.15);
  EXPECT_LT(r.board_rms_px_after, 0.45);  // 0.3 px per axis is 0.42 px RMS per corner
  EXPECT_LT(r.point_rms_px_after, 0.5);
  EXPECT_LT(r.iterations, 60);
}

TEST(BoardBundle, WithoutBoardCornersItRefuses) {
  Truth truth = make_truth(4);
  std::map<int, std::vector<CornerObservation>> none;
  EXPECT_THROW(refine_with_board(truth.model, none, truth.board_points), Error);
}

}  // namespace
}  // namespace ttool::scale
