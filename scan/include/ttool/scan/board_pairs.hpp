#pragma once
// Which photos to match, chosen from where each camera saw the board from. The board is detected
// before structure from motion anyway; with a calibration, each photo's board corners give its
// camera pose in a second. Matching a photo only with the photos taken from nearby directions
// (COLMAP's matches_importer with a pair list) skips the wide-baseline pairs that SIFT cannot
// match anyway, which are most of an exhaustive match of a capture ring.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "ttool/core/camera.hpp"
#include "ttool/scale/board.hpp"
#include "ttool/scale/detect.hpp"

namespace ttool::scan {

struct BoardView {
  Eigen::Vector3d centre_mm = Eigen::Vector3d::Zero();  // camera centre, board frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();      // optical axis (unit), board frame
  Eigen::Isometry3d camera_from_board = Eigen::Isometry3d::Identity();
  int corners = 0;                                      // board corners the pose rests on
  double rms_px = 0.0;                                  // their reprojection RMS
};

struct BoardCorrespondence {
  Eigen::Vector3d board_mm;  // a chessboard or marker corner, board frame
  Eigen::Vector2d pixel;     // where the photo shows it
};

// Chessboard and marker corners by corner id (scale::marker_corner_id for marker corners).
std::unordered_map<int, Eigen::Vector3d> board_corner_positions(const scale::Board& board);

// Every corner of `detection` that the board holds: its chessboard corners, then the corners of
// its markers that are not chessboard corners too.
std::vector<BoardCorrespondence> board_correspondences(const scale::BoardDetection& detection,
                                                       const std::unordered_map<int, Eigen::Vector3d>& board_xyz);

struct BoardViewOptions {
  int min_corners = 8;        // two markers at least: one marker's 4 corners leave a flip ambiguity
  double max_rms_px = 3.0;    // a pose that fits worse is a misdetection, not a view
};

// The camera of each photo whose detection gives a trustworthy pose, by photo name. `camera` is
// the calibration of the photos (their size); its distortion is undone exactly.
// Photos left out get a reason in `not_placed` when it is given ("5 corners", "RMS 7.2 px", ...).
std::map<std::string, BoardView> board_views(const std::map<std::string, scale::BoardDetection>& detections,
                                             const scale::Board& board, const Camera& camera,
                                             const BoardViewOptions& options = {},
                                             std::map<std::string, std::string>* not_placed = nullptr);

struct PairPlanOptions {
  // Photos whose directions from the tool differ by at most this are matched (SIFT rarely
  // matches beyond about 40 degrees of viewpoint change).
  double max_angle_deg = 50.0;
  // Every photo is also matched with at least this many of its nearest photos, so a sparse
  // capture stays connected.
  int min_neighbours = 8;
};

struct PairPlan {
  std::vector<std::pair<std::string, std::string>> pairs;  // each pair once, in `names` order
  int posed = 0;      // photos placed by the board
  int unposed = 0;    // photos the board did not place: matched with every other photo
  Eigen::Vector3d look_at_mm = Eigen::Vector3d::Zero();  // the point nearest all optical axes
};

// The pairs to match among `names`: posed photos by angle around the common look-at point,
// unposed photos with all others.
PairPlan plan_pairs(const std::vector<std::string>& names, const std::map<std::string, BoardView>& views,
                    const PairPlanOptions& options = {});

}  // namespace ttool::scan
