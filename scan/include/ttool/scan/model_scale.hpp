#pragma once
// The metric scale of a COLMAP model from the board corners seen in its registered photos.
#include <map>
#include <string>
#include <vector>

#include "ttool/core/colmap_model.hpp"
#include "ttool/scale/board.hpp"
#include "ttool/scale/detect.hpp"
#include "ttool/scale/scale_estimate.hpp"

namespace ttool::scan {

struct ModelScale {
  scale::ScaleEstimate estimate;  // board (mm, board plane z = 0) = s R x_model + t
  int photos_with_corners = 0;    // registered photos that show board corners
  SparseModel metric;             // the model moved into the board frame, in mm
};

// Views from the registered photos (COLMAP's intrinsics, whose exact unprojection undistorts the
// corners, and poses), triangulation and the robust similarity of scale_estimate.hpp. Throws
// ttool::Error when fewer than 2 registered photos show board corners, or (from the scale
// module) when too few corners are reliable.
ModelScale scale_model(const SparseModel& model, const std::map<std::string, scale::BoardDetection>& detections,
                       const scale::Board& board, const scale::ScaleOptions& options = {});

}  // namespace ttool::scan
