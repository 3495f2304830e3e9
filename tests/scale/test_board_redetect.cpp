// Generated boards, rasterised at known resolution, re-detected by our own detectors: every
// marker and corner must come back at its exact sub-pixel position.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <opencv2/imgproc.hpp>

#include "board_fixtures.hpp"
#include "ttool/scale/board_print.hpp"
#include "ttool/scale/detect.hpp"

namespace {

using namespace ttool::scale;
using ttool::scale::test::spec_of;

struct Errors {
  double chessboard_max = 0.0, chessboard_rms = 0.0;
  double marker_max = 0.0, marker_mean_x = 0.0, marker_mean_y = 0.0;
  int chessboard = 0, marker = 0;
};

Errors compare(const Board& board, const BoardRaster& raster, const BoardDetection& detection) {
  std::map<int, Eigen::Vector3d> truth;
  for (const BoardPoint& c : board.all_corners()) truth[c.id] = c.position_mm;
  Errors e;
  double chess_sq = 0.0;
  for (const CornerObservation& o : detection.corners) {
    const Eigen::Vector2d d = o.pixel - raster.pixel_of(truth.at(o.corner_id));
    if (is_marker_corner_id(o.corner_id)) {
      e.marker_max = std::max(e.marker_max, d.norm());
      e.marker_mean_x += d.x();
      e.marker_mean_y += d.y();
      ++e.marker;
    } else {
      e.chessboard_max = std::max(e.chessboard_max, d.norm());
      chess_sq += d.squaredNorm();
      ++e.chessboard;
    }
  }
  if (e.marker) {
    e.marker_mean_x /= e.marker;
    e.marker_mean_y /= e.marker;
  }
  if (e.chessboard) e.chessboard_rms = std::sqrt(chess_sq / e.chessboard);
  return e;
}

// A camera never images perfectly sharp edges; on them cornerSubPix is biased by up to 0.08 px
// (0.045 px after a 0.8 px blur), depending on where the corner falls inside its pixel.
cv::Mat camera_blur(const cv::Mat& image) {
  cv::Mat blurred;
  cv::GaussianBlur(image, blurred, cv::Size(0, 0), 0.8);
  return blurred;
}

TEST(BoardRedetect, GeneratedCharucoGivesEveryCornerAtItsPosition) {
  const Board board = make_board(spec_of(BoardLayout::Charuco, 7, 5, 20.3, 15.1));
  PrintOptions options;
  options.dpi = 150;  // 119.9 px squares; edges fall inside pixels
  options.margin_mm = 8;
  const BoardRaster raster = render_board_raster(board, options);
  BoardDetectionOptions with_marker_corners;
  with_marker_corners.charuco_marker_corners = true;
  for (const bool blurred : {false, true}) {
    const BoardDetection detection =
        detect_board(blurred ? camera_blur(raster.image) : raster.image, board, with_marker_corners);
    EXPECT_EQ(detection.markers.size(), board.markers.size());
    EXPECT_EQ(detection.chessboard_corners, static_cast<int>(board.chessboard_corners.size()));
    EXPECT_EQ(detection.corners.size(), board.all_corners().size());
    const Errors e = compare(board, raster, detection);
    std::printf("[ measured ] charuco re-detection (%s): chessboard corners max %.4f px rms %.4f px; marker corners "
                "max %.4f px (mean offset %+.4f, %+.4f px)\n",
                blurred ? "sigma 0.8 px blur" : "sharp", e.chessboard_max, e.chessboard_rms, e.marker_max,
                e.marker_mean_x, e.marker_mean_y);
    EXPECT_LT(e.chessboard_max, blurred ? 0.08 : 0.15);  // cornerSubPix itself is biased by up to 0.05 px here
    EXPECT_LT(e.marker_max, 0.3);
  }
}

TEST(BoardRedetect, GeneratedAprilTagGridGivesEveryCornerAtItsPosition) {
  const Board board = make_board(spec_of(BoardLayout::AprilTagGrid, 3, 4, 30.1, 22.3));
  PrintOptions options;
  options.dpi = 150;  // 132 px tags, 16.5 px bit cells
  options.margin_mm = 5;
  const BoardRaster raster = render_board_raster(board, options);
  for (const bool blurred : {false, true}) {
    const BoardDetection detection = detect_board(blurred ? camera_blur(raster.image) : raster.image, board);
    EXPECT_EQ(detection.markers.size(), board.markers.size());
    EXPECT_EQ(detection.corners.size(), board.all_corners().size());
    const Errors e = compare(board, raster, detection);
    std::printf("[ measured ] apriltag-grid re-detection (%s): corners max %.4f px (mean offset %+.4f, %+.4f px)\n",
                blurred ? "sigma 0.8 px blur" : "sharp", e.marker_max, e.marker_mean_x, e.marker_mean_y);
    // AprilTag's quad fit without edge refinement (ttool's default, AprilTagOptions) is off by up
    // to 0.68 px on these large sharp tags; with refine_edges it is 0.29 px.
    EXPECT_LT(e.marker_max, 0.75);
    // Without AprilTag's half-pixel shift the mean offset would be +0.5 px on both axes.
    EXPECT_LT(std::abs(e.marker_mean_x), 0.1);
    EXPECT_LT(std::abs(e.marker_mean_y), 0.1);
  }
}

}  // namespace
