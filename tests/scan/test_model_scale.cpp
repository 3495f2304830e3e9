// The scale step on a model with a known similarity: synthetic board photos whose poses are put
// into an arbitrary SfM frame, then recovered in the board frame in mm.
#include <gtest/gtest.h>

#include <random>

#include "board_scene_fixture.hpp"
#include "ttool/core/error.hpp"
#include "ttool/scan/model_scale.hpp"

namespace {

using ttool::scale::Board;



struct Scene {
  ttool::SparseModel metric;  // board frame, mm
  std::map<std::string, ttool::scale::BoardDetection> detections;
};

Scene board_scene(const Board& board, int photos, double noise_px, std::uint32_t seed) {
  Scene scene;
  const auto camera = ttool::Camera::radial_tangential(1280, 720, 900, 900, 639.5, 359.5, {-0.1, 0.02, 0, 0});
  scene.metric.cameras.emplace(1, camera);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_px);
  const Eigen::Vector3d centre(board.size_mm.x() / 2, board.size_mm.y() / 2, 0);
  for (int i = 0; i < photos; ++i) {
    const double az = 2 * M_PI * i / photos, tilt = 0.5 + 0.2 * (i % 3);
    const Eigen::Vector3d eye = centre + 450.0 * Eigen::Vector3d(std::sin(tilt) * std::cos(az), std::sin(tilt) * std::sin(az), -std::cos(tilt));
    ttool::ColmapImage image;
    image.image_id = i + 1;
    image.camera_id = 1;
    image.name = "photo" + std::to_string(i) + ".jpg";
    image.camera_from_world = ttool::test::camera_looking_at(eye, centre);
    ttool::scale::BoardDetection d;
    for (const auto& c : board.chessboard_corners) {
      const auto px = camera.project(image.camera_from_world * c.position_mm);
      if (!px || !camera.contains(*px)) continue;
      d.corners.push_back({c.id, *px + Eigen::Vector2d(noise(rng), noise(rng))});
    }
    d.chessboard_corners = static_cast<int>(d.corners.size());
    scene.detections.emplace(image.name, d);
    scene.metric.images.emplace(image.image_id, image);
  }
  return scene;
}

TEST(ModelScale, RecoversScaleAndBoardFrameFromAnArbitrarySfmFrame) {
  const Board board = ttool::test::charuco_7x9_board();
  const Scene scene = board_scene(board, 10, 0.2, 5);
  // COLMAP's frame: 1 unit = 173.2 mm, rotated and shifted.
  const double mm_per_unit = 173.2;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -1, 0.4).normalized()).toRotationMatrix();
  const ttool::SparseModel sfm = ttool::transformed(scene.metric, 1.0 / mm_per_unit, R, Eigen::Vector3d(0.4, -2, 3));
  // The similarity alone first: the scene's cameras are exact, so only the fit moves them.
  const ttool::scan::ModelScale s = ttool::scan::scale_model(sfm, scene.detections, board, {}, std::nullopt);
  const double rel = s.estimate.mm_per_unit / mm_per_unit - 1.0;
  double worst_centre = 0.0;
  for (const auto& [id, image] : scene.metric.images)
    worst_centre = std::max(worst_centre, (s.metric.images.at(id).centre() - image.centre()).norm());
  std::printf("[ measured ] synthetic: scale error %.4f %%, interval +-%.4f %%, residual %.3f mm, worst camera centre "
              "%.3f mm, %d corners used\n",
              100 * rel, 100 * s.estimate.relative_half_width(), s.estimate.rms_mm, worst_centre, s.estimate.corners_used);
  EXPECT_EQ(s.photos_with_corners, 10);
  EXPECT_LT(std::abs(rel), 2e-4);
  EXPECT_GT(mm_per_unit, s.estimate.ci_low);
  EXPECT_LT(mm_per_unit, s.estimate.ci_high);
  EXPECT_LT(s.estimate.rms_mm, 0.1);
  EXPECT_LT(worst_centre, 0.5);

  // Then with the board bundle adjustment. The scene has no SfM points, so every camera becomes a
  // resection from its own ~48 noisy corners: within a millimetre, and the board refit stays at 1.
  const ttool::scan::ModelScale b = ttool::scan::scale_model(sfm, scene.detections, board);
  ASSERT_TRUE(b.bundle && b.after_bundle);
  double worst_bundled = 0.0;
  for (const auto& [id, image] : scene.metric.images)
    worst_bundled = std::max(worst_bundled, (b.metric.images.at(id).centre() - image.centre()).norm());
  std::printf("[ measured ] with the board bundle: board %.3f -> %.3f px RMS, refit %+.4f %%, worst camera centre %.3f mm\n",
              b.bundle->board_rms_px_before, b.bundle->board_rms_px_after, 100 * (b.after_bundle->mm_per_unit - 1.0),
              worst_bundled);
  EXPECT_LT(b.bundle->board_rms_px_after, b.bundle->board_rms_px_before + 1e-9);
  EXPECT_LT(std::abs(b.after_bundle->mm_per_unit - 1.0), 2e-4);
  EXPECT_LT(worst_bundled, 1.0);
}

TEST(ModelScale, BoardInOnePhotoOnlyIsRefused) {
  const Board board = ttool::test::charuco_7x9_board();
  Scene scene = board_scene(board, 4, 0.2, 6);
  for (auto& [name, d] : scene.detections)
    if (name != "photo0.jpg") d.corners.clear();
  try {
    ttool::scan::scale_model(scene.metric, scene.detections, board);
    FAIL() << "a scale came from one photo";
  } catch (const ttool::Error& e) {
    EXPECT_NE(std::string(e.what()).find("only 1 of the 4 registered photos"), std::string::npos) << e.what();
  }
}

TEST(ModelScale, TooFewCornersIsRefused) {
  const Board board = ttool::test::charuco_7x9_board();
  Scene scene = board_scene(board, 4, 0.2, 7);
  for (auto& [name, d] : scene.detections) d.corners.resize(std::min<std::size_t>(d.corners.size(), 5));
  try {
    ttool::scan::scale_model(scene.metric, scene.detections, board);
    FAIL() << "a scale came from 5 corners";
  } catch (const ttool::Error& e) {
    EXPECT_NE(std::string(e.what()).find("board corners were triangulated reliably"), std::string::npos) << e.what();
  }
}

}  // namespace
