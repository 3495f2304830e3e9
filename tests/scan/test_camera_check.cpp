// Cameras that SfM misplaced, found and moved with the board: a ring capture whose SfM model is
// the truth in an arbitrary similarity frame, with cameras put where COLMAP put three brad-point
// photos (70-200 mm off).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "board_scene_fixture.hpp"
#include "ttool/scan/camera_check.hpp"
#include "ttool/scan/checked_model.hpp"

namespace {

using ttool::ColmapImage;
using ttool::SparseModel;

const ttool::Camera kCamera = ttool::Camera::radial_tangential(1600, 1200, 1400, 1400, 799.5, 599.5, {-0.2, 0.05, 0, 0});

struct RingScene {
  SparseModel model;  // COLMAP units: board = kScale * kRotation * x + kShift
  std::map<std::string, ttool::scale::BoardDetection> detections;
  std::map<int, Eigen::Vector3d> true_centres_mm;
};

const double kScale = 85.0;  // mm per SfM unit, as on the benchmark's captures
const Eigen::Matrix3d kRotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
const Eigen::Vector3d kShift(120, -40, 300);

Eigen::Vector3d to_sfm(const Eigen::Vector3d& board_mm) { return kRotation.transpose() * (board_mm - kShift) / kScale; }

Eigen::Isometry3d pose_in_sfm(const Eigen::Isometry3d& camera_from_board) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = camera_from_board.linear() * kRotation;
  T.translation() = (camera_from_board.linear() * kShift + camera_from_board.translation()) / kScale;
  return T;
}

// 40 photos on rings at 25, 45 and 65 degrees, 400 mm from a point 60 mm above the board, and
// `points` points above the board each seen by every photo.
RingScene ring_scene(const ttool::scale::Board& board, int points = 30) {
  RingScene s;
  s.model.cameras.emplace(1, kCamera);
  const Eigen::Vector3d target(board.size_mm.x() / 2, board.size_mm.y() / 2, -60);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::uniform_real_distribution<double> spread(-20.0, 20.0);
  for (int p = 0; p < points; ++p) {
    ttool::ColmapPoint point;
    point.point3d_id = p + 1;
    point.position = to_sfm(target + Eigen::Vector3d(spread(rng), spread(rng), spread(rng)));
    s.model.points.emplace(point.point3d_id, point);
  }
  const std::pair<double, int> rings[] = {{25, 14}, {45, 14}, {65, 12}};
  int id = 1;
  for (const auto& [elevation, count] : rings) {
    for (int k = 0; k < count; ++k, ++id) {
      const double az = 2 * M_PI * k / count, el = elevation * M_PI / 180;
      const Eigen::Vector3d eye =
          target + 400.0 * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), -std::sin(el));
      const Eigen::Isometry3d T = ttool::test::camera_looking_at(eye, target);
      ColmapImage image;
      image.image_id = id;
      image.camera_id = 1;
      image.name = "photo_" + std::to_string(id) + ".jpg";
      image.camera_from_world = pose_in_sfm(T);
      for (auto& [pid, point] : s.model.points) {
        const auto px = kCamera.project(image.camera_from_world * point.position);
        image.keypoints.push_back(px ? *px : Eigen::Vector2d::Zero());
        image.point3d_ids.push_back(pid);
        point.track.push_back({id, static_cast<int>(image.keypoints.size()) - 1});
      }
      ttool::scale::BoardDetection d;
      for (const auto& c : board.all_corners()) {
        const auto px = kCamera.project(T * c.position_mm);
        if (!px || !kCamera.contains(*px)) continue;
        d.corners.push_back({c.id, *px + Eigen::Vector2d(noise(rng), noise(rng))});
      }
      s.detections.emplace(image.name, d);
      s.true_centres_mm.emplace(id, eye);
      s.model.images.emplace(id, image);
    }
  }
  return s;
}

// Where COLMAP put a camera that it got wrong: `offset_mm` away and turned by `turn_deg`.
void misplace(ColmapImage& image, const Eigen::Vector3d& offset_mm, double turn_deg) {
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(turn_deg * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d centre = image.centre() + kRotation.transpose() * offset_mm / kScale;
  image.camera_from_world.linear() = turn * image.camera_from_world.linear();
  image.camera_from_world.translation() = -image.camera_from_world.linear() * centre;
}

Eigen::Vector3d centre_in_board_mm(const ColmapImage& image) { return kScale * (kRotation * image.centre()) + kShift; }

// The model in the board frame, as the board's scale estimate and bundle give it.
SparseModel metric(const SparseModel& model) { return ttool::transformed(model, kScale, kRotation, kShift); }

// A similarity from the board's scale estimate, 0.3 % off in scale (far worse than the scans'
// 0.03 %), so that the board poses are put through an inexact one.
ttool::scale::Similarity board_similarity() {
  ttool::scale::Similarity s;
  s.scale = kScale * 1.003;
  s.rotation = kRotation;
  s.translation = kShift;
  return s;
}

TEST(CameraCheck, FindsTheCamerasSfmMisplacedAndPutsThemWhereTheBoardSees) {
  const ttool::scale::Board board = ttool::test::charuco_7x9_board();
  RingScene s = ring_scene(board);
  misplace(s.model.images.at(37), {185, -83, 11}, 8.0);
  misplace(s.model.images.at(38), {1.5, 0, 0}, 0.0);  // about 5 px: what the planar ambiguity leaves
  misplace(s.model.images.at(5), {0.2, 0.1, 0}, 0.0);  // within the noise: left alone

  const ttool::scan::CameraCheck check = ttool::scan::check_cameras_against_board(metric(s.model), s.detections, board);
  EXPECT_EQ(check.checked, 40);
  EXPECT_EQ(check.agreeing, 38);
  EXPECT_DOUBLE_EQ(check.bound_px, 3.0) << "0.3 px of corner noise: the 3 px floor holds";
  ASSERT_EQ(check.misplaced.size(), 2u);
  EXPECT_EQ(check.misplaced[0].name, "photo_37.jpg");
  EXPECT_NEAR(check.misplaced[0].offset_mm, Eigen::Vector3d(185, -83, 11).norm(), 3.0);
  EXPECT_GT(check.misplaced[0].board_rms_px, 100.0);
  EXPECT_EQ(check.misplaced[1].name, "photo_38.jpg");
  EXPECT_GT(check.misplaced[1].board_rms_px, 3.0);
  EXPECT_LT(check.misplaced[1].board_rms_px, 8.0);

  const auto similarity = board_similarity();
  ttool::scan::repose_misplaced_cameras(s.model, check, similarity);
  for (int id : {37, 38}) {
    // Through the similarity's 0.3 % scale error, which the board bundle then takes out.
    EXPECT_LT((centre_in_board_mm(s.model.images.at(id)) - s.true_centres_mm.at(id)).norm(), 2.5)
        << "photo " << id << " is back where it was taken";
    for (auto p : s.model.images.at(id).point3d_ids) EXPECT_EQ(p, -1) << "its feature matches are left out";
  }
  for (const auto& [pid, point] : s.model.points) {
    EXPECT_EQ(point.track.size(), 38u);
    for (const auto& e : point.track) EXPECT_TRUE(e.image_id != 37 && e.image_id != 38);
  }
  EXPECT_LT((centre_in_board_mm(s.model.images.at(5)) - s.true_centres_mm.at(5)).norm(), 0.3);
}

TEST(CameraCheck, AModelMostlyOffTheBoardIsWrongAndIsNotPatched) {
  const ttool::scale::Board board = ttool::test::charuco_7x9_board();
  RingScene s = ring_scene(board);
  // A mapper that settled on a wrong model: every camera but a few turned and moved.
  for (auto& [id, image] : s.model.images) {
    if (id % 10 == 0) continue;
    misplace(image, {std::sin(id) * 150.0, std::cos(id) * 150.0, 20.0}, 40.0 + id);
  }
  const ttool::scan::CameraCheck check = ttool::scan::check_cameras_against_board(metric(s.model), s.detections, board);
  EXPECT_GE(check.checked, 4);
  EXPECT_LE(check.agreeing, 4);
  EXPECT_FALSE(check.model_agrees());
  const SparseModel before = s.model;
  ttool::scan::repose_misplaced_cameras(s.model, check, board_similarity());
  for (const auto& [id, image] : s.model.images) {
    EXPECT_TRUE(image.camera_from_world.isApprox(before.images.at(id).camera_from_world)) << "photo " << id;
  }
  EXPECT_EQ(s.model.points.size(), before.points.size());
}

TEST(CameraCheck, PhotosWithFewChessboardCornersAreNotChecked) {
  const ttool::scale::Board board = ttool::test::charuco_7x9_board();
  RingScene s = ring_scene(board);
  misplace(s.model.images.at(12), {150, 0, 0}, 10.0);
  s.detections.at("photo_12.jpg").corners.resize(3);  // the tool hides the rest
  const auto check = ttool::scan::check_cameras_against_board(metric(s.model), s.detections, board);
  EXPECT_EQ(check.checked, 39);
  EXPECT_EQ(check.agreeing, 39);
  EXPECT_TRUE(check.misplaced.empty());
}

TEST(CameraCheck, RemovedPhotosLeaveNoObservationBehind) {
  const ttool::scale::Board board = ttool::test::charuco_7x9_board();
  RingScene s = ring_scene(board);
  ttool::scan::remove_images(s.model, {"photo_3.jpg", "photo_4.jpg"});
  EXPECT_EQ(s.model.images.size(), 38u);
  EXPECT_FALSE(s.model.images.count(3));
  for (const auto& [pid, point] : s.model.points) {
    EXPECT_EQ(point.track.size(), 38u);
    for (const auto& e : point.track) EXPECT_TRUE(e.image_id != 3 && e.image_id != 4);
  }
}

TEST(CheckedModel, AMisplacedCameraEndsWhereThePhotoWasTakenAndTheScaleIsUnpulled) {
  const ttool::scale::Board board = ttool::test::charuco_7x9_board();
  RingScene s = ring_scene(board);
  // What COLMAP built on the brad-point capture: three neighbouring photos registered together,
  // with points only they see, as one rigid piece in the wrong place.
  const Eigen::Isometry3d piece = Eigen::Translation3d(kRotation.transpose() * Eigen::Vector3d(185, -83, 11) / kScale) *
                                  Eigen::AngleAxisd(0.14, Eigen::Vector3d(0, 1, 1).normalized());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> spread(-20.0, 20.0);
  const Eigen::Vector3d target(board.size_mm.x() / 2, board.size_mm.y() / 2, -60);
  for (int id : {36, 37, 38}) {
    auto& image = s.model.images.at(id);
    image.camera_from_world = image.camera_from_world * piece.inverse();
    image.keypoints.clear();
    image.point3d_ids.clear();
  }
  for (auto& [pid, point] : s.model.points) {
    point.track.erase(std::remove_if(point.track.begin(), point.track.end(),
                                     [](const auto& e) { return e.image_id >= 36 && e.image_id <= 38; }),
                      point.track.end());
  }
  for (int p = 0; p < 300; ++p) {
    ttool::ColmapPoint point;
    point.point3d_id = 1000 + p;
    point.position = piece * to_sfm(target + Eigen::Vector3d(spread(rng), spread(rng), spread(rng)));
    for (int id : {36, 37, 38}) {
      auto& image = s.model.images.at(id);
      image.keypoints.push_back(*kCamera.project(image.camera_from_world * point.position));
      image.point3d_ids.push_back(point.point3d_id);
      point.track.push_back({id, static_cast<int>(image.keypoints.size()) - 1});
    }
    s.model.points.emplace(point.point3d_id, point);
  }
  ttool::scan::SfmResult sfm_result;
  sfm_result.model = s.model;
  ttool::scan::SfmOptions sfm;
  ttool::scan::ScanOptions options;
  // On this clean scene the bundle itself would carry the free piece onto the board; on the real
  // capture the piece was tied into the model and the bundle dropped its board corners instead.
  // A bundle that moves nothing stands for that trap.
  options.board_bundle->max_iterations = 0;
  ttool::scan::BoardCheck board_check;
  board_check.detections = s.detections;
  std::vector<std::string> warnings;
  const auto checked = ttool::scan::scale_and_check_model(sfm_result, sfm, options, {}, board, board_check,
                                                          [&](const std::string& w) { warnings.push_back(w); });
  EXPECT_EQ(checked.mapper_runs, 1);
  ASSERT_EQ(checked.reposed.size(), 3u);
  EXPECT_EQ(checked.reposed[0]["image"], "photo_36.jpg");
  EXPECT_TRUE(checked.left_out.empty());
  ASSERT_EQ(warnings.size(), 3u);
  EXPECT_NE(warnings[0].find("COLMAP misplaced photo_36.jpg"), std::string::npos) << warnings[0];
  double worst = 0.0;
  for (const auto& [id, image] : checked.scale.metric.images) {
    worst = std::max(worst, (image.centre() - s.true_centres_mm.at(id)).norm());
  }
  EXPECT_LT(worst, 1.0) << "every camera, the three misplaced ones included";
  EXPECT_NEAR(checked.scale.estimate.mm_per_unit, kScale, 2e-4 * kScale) << "the scale without the piece's pull";
}

}  // namespace
