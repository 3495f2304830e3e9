#pragma once
// The metric scale of a COLMAP model from the board corners seen in its registered photos.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ttool/core/colmap_model.hpp"
#include "ttool/scale/board.hpp"
#include "ttool/scale/board_bundle.hpp"
#include "ttool/scale/detect.hpp"
#include "ttool/scale/scale_estimate.hpp"

namespace ttool::scan {

struct ModelScale {
  scale::ScaleEstimate estimate;  // board (mm, board plane z = 0) = s R x_model + t
  int photos_with_corners = 0;    // registered photos that show board corners
  SparseModel metric;             // the model moved into the board frame, in mm
  // With the board bundle adjustment: what it did, and the board fit measured again on the
  // refined cameras (its scale is then ~1: what is left of the scale error, and its interval).
  std::optional<scale::BoardBundleReport> bundle;
  std::optional<scale::ScaleEstimate> after_bundle;
};

// Views from the registered photos (COLMAP's intrinsics, whose exact unprojection undistorts the
// corners, and poses), triangulation and the robust similarity of scale_estimate.hpp. Throws
// ttool::Error when fewer than 2 registered photos show board corners, or (from the scale
// module) when too few corners are reliable. With `bundle`, the metric model's cameras and points
// are then refined against the board held at its printed geometry (board_bundle.hpp).
ModelScale scale_model(const SparseModel& model, const std::map<std::string, scale::BoardDetection>& detections,
                       const scale::Board& board, const scale::ScaleOptions& options = {},
                       const std::optional<scale::BoardBundleOptions>& bundle = scale::BoardBundleOptions{});

}  // namespace ttool::scan
