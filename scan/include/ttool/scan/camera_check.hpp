#pragma once
// Cameras that structure from motion misplaced, found with the board. On a bare, shiny tool the
// multi-threaded mapper sometimes registers a few photos at a wrong but self-consistent pose, and
// sometimes settles on a wrong model altogether. On a brad-point capture three top-ring photos
// came out 70-200 mm off: seen almost square-on, the board's image hardly tells that pose from
// the true one (the planar pose ambiguity), so their board corners missed by only 5-9 px and
// were dropped as outliers by the board bundle, which left the cameras where they were, to be
// carved from.
//
// After the board bundle the good cameras show the chessboard corners within a fraction of a
// pixel (0.14-0.38 px on that capture, under 2 px at 640x480), so a camera that misses them by
// several pixels is misplaced. It is put where its board corners alone place it, its feature
// matches (which misled COLMAP) left out, and the bundle runs again; a camera that still misses
// the board then is left out of the model.
#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "ttool/core/colmap_model.hpp"
#include "ttool/scale/board.hpp"
#include "ttool/scale/detect.hpp"
#include "ttool/scale/similarity.hpp"

namespace ttool::scan {

struct CameraCheckOptions {
  // A camera is misplaced when its chessboard corners reproject worse (RMS) than `median_factor`
  // times the median camera's RMS, held between `min_bound_px` and `max_bound_px` (the cap keeps a
  // model that is mostly wrong from raising its own bound).
  double min_bound_px = 3.0;
  double max_bound_px = 8.0;
  double median_factor = 6.0;
  // A photo must show this many chessboard corners to be checked.
  int min_corners = 4;
};

struct MisplacedCamera {
  std::string name;
  double board_rms_px = 0.0;  // its chessboard corners through its camera
  // Where its board corners alone put it (board_pairs.hpp), when they give a pose.
  std::optional<Eigen::Isometry3d> camera_from_board;
  double offset_mm = 0.0;     // its centre against that pose's; NaN without one
};

struct CameraCheck {
  int checked = 0;     // registered photos with enough chessboard corners
  int agreeing = 0;    // of them, the cameras within the bound
  double bound_px = 0.0;
  std::vector<MisplacedCamera> misplaced;

  // False when most checked cameras miss the board: the model itself is wrong, not a few of its
  // cameras, and patching it would keep little of COLMAP's work.
  bool model_agrees() const { return checked == 0 || 2 * agreeing > checked; }
};

// Checks every registered camera of `metric`, a model in the board frame (mm) refined by the
// board bundle, against the chessboard corners its photo shows.
CameraCheck check_cameras_against_board(const SparseModel& metric,
                                        const std::map<std::string, scale::BoardDetection>& detections,
                                        const scale::Board& board, const CameraCheckOptions& options = {});

// Moves each misplaced camera of `model` (COLMAP units; board = sfm_to_board(x)) to the pose its
// board corners give and leaves its feature matches out. A photo whose corners give no pose keeps
// its camera. Does nothing when the model does not agree with the board.
void repose_misplaced_cameras(SparseModel& model, const CameraCheck& check, const scale::Similarity& sfm_to_board);

// Removes the photos named from the model, and their observations from the points' tracks.
void remove_images(SparseModel& model, const std::set<std::string>& names);

}  // namespace ttool::scan
