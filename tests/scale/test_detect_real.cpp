// Detection on real photos nobody here made (shared/data/markers).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "board_fixtures.hpp"
#include "test_data.hpp"
#include "ttool/core/camera_io.hpp"
#include "ttool/scale/detect.hpp"
#include "ttool/scale/triangulate.hpp"

namespace {

using namespace ttool::scale;
using ttool::scale::test::spec_of;

struct PoseFit {
  double rms_px = 0.0;
  int points = 0;
};

// The board pose from our corner ids and board coordinates (mm), and its reprojection RMS.
struct Pose {
  cv::Mat K, dist, rvec, tvec;
};

// The board pose from our corner ids and board coordinates (mm), and its reprojection RMS.
PoseFit board_pose_rms(const BoardDetection& detection, const Board& board, const ttool::Camera& camera,
                       bool chessboard_only, Pose* pose_out = nullptr) {
  std::map<int, Eigen::Vector3d> layout;
  for (const BoardPoint& c : board.all_corners()) layout[c.id] = c.position_mm;
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (const CornerObservation& o : detection.corners) {
    if (chessboard_only && is_marker_corner_id(o.corner_id)) continue;
    const Eigen::Vector3d& p = layout.at(o.corner_id);
    object.emplace_back(p.x(), p.y(), p.z());
    image.emplace_back(o.pixel.x(), o.pixel.y());
  }
  cv::Mat K(3, 3, CV_64F), dist(1, static_cast<int>(camera.distortion().size()), CV_64F);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) K.at<double>(r, c) = camera.K()(r, c);
  }
  for (std::size_t i = 0; i < camera.distortion().size(); ++i) dist.at<double>(0, static_cast<int>(i)) = camera.distortion()[i];
  cv::Mat rvec, tvec;
  EXPECT_TRUE(cv::solvePnP(object, image, K, dist, rvec, tvec, false, cv::SOLVEPNP_ITERATIVE));
  std::vector<cv::Point2d> projected;
  cv::projectPoints(object, rvec, tvec, K, dist, projected);
  double sq = 0.0;
  for (std::size_t i = 0; i < image.size(); ++i) sq += std::pow(cv::norm(projected[i] - image[i]), 2);
  if (pose_out) *pose_out = {K, dist, rvec, tvec};
  return {std::sqrt(sq / static_cast<double>(image.size())), static_cast<int>(image.size())};
}

// Marker centres (the diagonals' intersection, as scale bars use them) against the board pose.
double marker_centre_rms(const BoardDetection& detection, const Board& board, const ttool::Camera& camera,
                         const Pose& pose) {
  View view{"photo", camera, Eigen::Isometry3d::Identity(), marker_corner_observations(detection.markers)};
  double sq = 0.0;
  int n = 0;
  for (const CornerObservation& o : marker_centre_observations(view)) {
    const BoardMarker* m = board.find_marker(o.corner_id - kMarkerCentreIdBase);
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const auto& c : m->corners_mm) centre += c / 4.0;
    std::vector<cv::Point2d> projected;
    cv::projectPoints(std::vector<cv::Point3d>{{centre.x(), centre.y(), centre.z()}}, pose.rvec, pose.tvec, pose.K,
                      pose.dist, projected);
    sq += std::pow(projected[0].x - o.pixel.x(), 2) + std::pow(projected[0].y - o.pixel.y(), 2);
    ++n;
  }
  return n ? std::sqrt(sq / n) : 1e9;
}

TEST(DetectReal, CharucoBoardFoundInBothPhotosWithSubPixelPose) {
  TTOOL_REAL_DATA_OR_SKIP(data);
  const auto dir = data / "markers" / "charuco";
  const ttool::Camera camera = ttool::read_opencv_camera_yaml(dir / "camera.yml");
  BoardSpec spec = spec_of(BoardLayout::Charuco, 7, 5, 40, 20);
  spec.dictionary = "DICT_6X6_250";
  const Board board = make_board(spec);
  struct Expect {
    const char* file;
    std::size_t min_markers;
    int min_chessboard;
  };
  for (const Expect& e : {Expect{"choriginal.jpg", 17, 24}, Expect{"chocclusion_original.jpg", 8, 10}}) {
    const BoardDetection detection = detect_board_in_file(dir / e.file, board);
    ASSERT_EQ(detection.corners.size(), static_cast<std::size_t>(detection.chessboard_corners)) << "charuco default";
    Pose pose;
    const PoseFit chess = board_pose_rms(detection, board, camera, true, &pose);
    const double centres = marker_centre_rms(detection, board, camera, pose);
    BoardDetectionOptions with_marker_corners;
    with_marker_corners.charuco_marker_corners = true;
    const PoseFit all = board_pose_rms(detect_board_in_file(dir / e.file, board, with_marker_corners), board, camera, false);
    std::printf("[ measured ] %s: %zu markers, %d chessboard corners; board pose RMS %.3f px on the chessboard "
                "corners; marker centres %.3f px from that pose; with the %zu ArUco marker corners too %.3f px\n",
                e.file, detection.markers.size(), detection.chessboard_corners, chess.rms_px, centres,
                4 * detection.markers.size(), all.rms_px);
    EXPECT_GE(detection.markers.size(), e.min_markers) << e.file;
    EXPECT_GE(detection.chessboard_corners, e.min_chessboard) << e.file;
    EXPECT_LT(chess.rms_px, 0.5) << e.file;
    EXPECT_LT(centres, 1.0) << e.file;
    // Why charuco leaves marker corners out by default: they are biased on real photos.
    EXPECT_GT(all.rms_px, 2.0 * chess.rms_px) << e.file;
  }
}

struct ExpectedTag {
  int id = 0;
  std::array<Eigen::Vector2d, 4> p;  // AprilTag's order and pixel convention
};

std::vector<ExpectedTag> read_expected(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<ExpectedTag> tags;
  std::string line;
  while (std::getline(in, line)) {
    ExpectedTag t;
    if (std::sscanf(line.c_str(), "%d, (%lf %lf), (%lf %lf), (%lf %lf), (%lf %lf)", &t.id, &t.p[0].x(), &t.p[0].y(),
                    &t.p[1].x(), &t.p[1].y(), &t.p[2].x(), &t.p[2].y(), &t.p[3].x(), &t.p[3].y()) == 9) {
      tags.push_back(t);
    }
  }
  return tags;
}

// The quad's smallest height: area over its longest side. Under ~10 px a tag is too small or
// too oblique for its corners to be defined within a pixel.
double smallest_height(const std::array<Eigen::Vector2d, 4>& q) {
  double area = 0.0, longest = 0.0;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d& a = q[k];
    const Eigen::Vector2d& b = q[(k + 1) % 4];
    area += a.x() * b.y() - b.x() * a.y();
    longest = std::max(longest, (b - a).norm());
  }
  return std::abs(area) / 2.0 / longest;
}

TEST(DetectReal, AprilTagCornersMatchTheExpectedDetections) {
  TTOOL_REAL_DATA_OR_SKIP(data);
  const auto dir = data / "markers" / "apriltag";
  int photos = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".jpg") continue;
    ++photos;
    const auto expected = read_expected(std::filesystem::path(entry.path()).replace_extension(".txt"));
    ASSERT_FALSE(expected.empty()) << entry.path();
    const auto detections = detect_apriltags(cv::imread(entry.path().string(), cv::IMREAD_GRAYSCALE));
    int found = 0;
    double worst = 0.0, worst_well_posed = 0.0;
    for (const ExpectedTag& t : expected) {
      double best = 1e9;
      for (const MarkerDetection& d : detections) {
        if (d.id != t.id) continue;
        double err = 0.0;
        // Ours are TL, TR, BR, BL in ttool pixels; AprilTag's BL, BR, TR, TL half a pixel on. The
        // expected values come from AprilTag's reference configuration, which is ttool's default.
        for (int k = 0; k < 4; ++k) {
          err = std::max(err, (d.corners[3 - k] + Eigen::Vector2d(0.5, 0.5) - t.p[k]).norm());
        }
        best = std::min(best, err);
      }
      const double height = smallest_height(t.p);
      if (best > 3.0) {
        std::printf("[ measured ] %s: expected tag not found (smallest height %.1f px)\n",
                    entry.path().filename().c_str(), height);
        continue;
      }
      ++found;
      worst = std::max(worst, best);
      if (height >= 10.0) worst_well_posed = std::max(worst_well_posed, best);
      else std::printf("[ measured ] %s: oblique tag (smallest height %.1f px) off by %.3f px\n",
                       entry.path().filename().c_str(), height, best);
    }
    std::printf("[ measured ] %s: %d of %zu expected tags found; max corner error %.3f px (%.3f px on tags at least 10 "
                "px high)\n",
                entry.path().filename().c_str(), found, expected.size(), worst, worst_well_posed);
    EXPECT_EQ(found, static_cast<int>(expected.size())) << entry.path();
    EXPECT_LE(worst, 1.0) << entry.path();
  }
  EXPECT_EQ(photos, 3);
}

}  // namespace
