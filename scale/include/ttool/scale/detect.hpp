#pragma once
#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "ttool/scale/board.hpp"

// Marker and board-corner detection with sub-pixel corners. Every pixel is in ttool's (OpenCV's)
// convention: the centre of the top-left pixel is (0, 0).
namespace ttool::scale {

// One marker seen in an image. Corners are in the marker's own order (TL, TR, BR, BL as the
// marker is printed upright), whatever its rotation in the image.
struct MarkerDetection {
  int id = 0;
  std::array<Eigen::Vector2d, 4> corners;
};

// One board corner (ids in board.hpp) seen at a pixel.
struct CornerObservation {
  int corner_id = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
};

// ArUco markers of an OpenCV dictionary (DICT_6X6_250, ...), corners refined to sub-pixel
// (CORNER_REFINE_SUBPIX). `image` is 8-bit grey or BGR. Sorted by id.
std::vector<MarkerDetection> detect_aruco_markers(const cv::Mat& image, const std::string& dictionary);

struct AprilTagOptions {
  // Full resolution finds small and oblique tags that AprilTag's default of 2 misses.
  float quad_decimate = 1.0f;
  float quad_sigma = 0.0f;
  int threads = 1;
  int max_hamming = 2;  // bits corrected (AprilTag's default); boards keep only their ids, once each
  // AprilTag's edge refinement: off, as in AprilTag's reference test. On real photos
  // (shared/data/markers/apriltag) it loses 1 of 47 tags and moves corners by up to 0.8 px
  // (2.3 px on an oblique tag) with no net shrink or growth; on rendered oblique tags it gains
  // 0.04 px mean (0.062 vs 0.103 px), on large sharp tags it halves the worst corner (0.29 vs
  // 0.68 px). Finding every tag on real photos matters more to a scan than those gains.
  bool refine_edges = false;
};
// tag36h11 tags through the AprilTag C library. AprilTag puts the top-left pixel's centre at
// (0.5, 0.5); the corners returned here are shifted by -0.5 into ttool's convention. Sorted by id,
// then by position (several tags may share an id in a scene).
std::vector<MarkerDetection> detect_apriltags(const cv::Mat& image, const AprilTagOptions& options = {});

// The four corners of every marker, as observations of the corner ids 10000 + 4 id + k.
std::vector<CornerObservation> marker_corner_observations(const std::vector<MarkerDetection>& markers);

struct BoardDetectionOptions {
  // Also report the ArUco marker corners of a charuco board. Off by default: on real photos the
  // refined marker corners sit about 1.3 px inside the marker (blur rounds their outer corner;
  // measured on shared/data/markers/charuco), which would shrink every marker and bias the scale,
  // while the chessboard saddles are unbiased. Marker centres (scale bars) are unaffected.
  bool charuco_marker_corners = false;
  int charuco_min_markers = 2;    // adjacent markers needed to interpolate a chessboard corner
  AprilTagOptions apriltag;
};

struct BoardDetection {
  std::vector<MarkerDetection> markers;   // only markers of this board; ids seen twice are dropped
  std::vector<CornerObservation> corners; // sorted by corner id
  int chessboard_corners = 0;             // how many of `corners` are ChArUco chessboard corners
};

// The board's markers and corners in one image: ChArUco chessboard corners come from
// cv::aruco::interpolateCornersCharuco, refined again with cornerSubPix; an apriltag-grid gives
// its tag corners.
BoardDetection detect_board(const cv::Mat& image, const Board& board, const BoardDetectionOptions& options = {});
// Reads the image (ttool::Error naming it when it cannot be read) and detects the board.
BoardDetection detect_board_in_file(const std::filesystem::path& image, const Board& board,
                                    const BoardDetectionOptions& options = {});

}  // namespace ttool::scale
