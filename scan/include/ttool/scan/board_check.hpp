#pragma once
// The board in the photos, looked for before structure from motion: it fails in seconds, not
// minutes, when board.yaml does not describe the printed board, and its detections are reused
// for the scale.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "ttool/scale/board.hpp"
#include "ttool/scale/detect.hpp"

namespace ttool::scan {

struct BoardCheckOptions {
  scale::BoardDetectionOptions detection;
  // Marker corners are compared with a homography fitted to each marker and its 4 nearest
  // neighbours (local, so lens distortion hardly matters); the median residual over all groups,
  // relative to the marker's side in pixels, must stay under this.
  double max_layout_residual = 0.15;
};

struct BoardCheck {
  std::map<std::string, scale::BoardDetection> detections;  // by photo name, every photo
  int photos_with_markers = 0;
  int markers_seen = 0;           // board markers over all photos
  int foreign_markers_seen = 0;   // markers of the board's dictionary whose ids are not on the board
  double layout_residual = 0.0;   // the median relative residual above; 0 when no group had 3 markers
  int layout_groups = 0;
};

// Detects the board in every photo. Throws ttool::Error naming `board_source` when no photo shows
// a marker of the board (saying which dictionary the photos do show, when another one is found),
// when most markers seen are not on the board, or when the markers do not sit where the board
// puts them (square, marker size, rows or columns differ from the print).
BoardCheck check_board_in_photos(const std::filesystem::path& images_dir, const std::vector<std::string>& names,
                                 const scale::Board& board, const std::string& board_source,
                                 const BoardCheckOptions& options = {});

}  // namespace ttool::scan
