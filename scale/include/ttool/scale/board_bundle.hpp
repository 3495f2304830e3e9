#pragma once
// Bundle adjustment of a metric model with the printed board held fixed. A similarity fitted to
// triangulated corners only rescales SfM's cameras, so their own errors (a few mm on a weakly
// textured scene) stay, and the visual hull carved from them erodes. Here the camera poses and
// the SfM points are refined together against every photo's board corners at their exact printed
// positions: the board fixes the gauge and the scale, the SfM points tie in the photos that see
// little of the board.
#include <Eigen/Core>
#include <map>
#include <vector>

#include "ttool/core/colmap_model.hpp"
#include "ttool/scale/detect.hpp"

namespace ttool::scale {

struct BoardBundleOptions {
  int max_iterations = 50;
  double huber_px = 1.0;           // residuals beyond this count linearly (robust to stray matches)
  double max_error_px = 4.0;       // observations still further than this after a first pass are dropped
  double board_weight = 1.0;       // relative weight of a board corner against an SfM observation
  double tolerance = 1e-9;         // stop when the cost drops by less than this fraction
};

struct BoardBundleReport {
  int iterations = 0;
  int images = 0;
  int points = 0;
  int point_observations = 0;
  int board_observations = 0;
  int observations_dropped = 0;
  double point_rms_px_before = 0.0, point_rms_px_after = 0.0;
  double board_rms_px_before = 0.0, board_rms_px_after = 0.0;
};

// `model` is metric in the board frame (mm); `board_points_mm` are the board's corners by id and
// `corners` each image's detected corners (by image id). Intrinsics stay fixed; poses, points and
// the points' errors are updated in place. Throws ttool::Error when no image sees 3 board corners.
BoardBundleReport refine_with_board(SparseModel& model, const std::map<int, std::vector<CornerObservation>>& corners,
                                    const std::map<int, Eigen::Vector3d>& board_points_mm,
                                    const BoardBundleOptions& options = {});

}  // namespace ttool::scale
