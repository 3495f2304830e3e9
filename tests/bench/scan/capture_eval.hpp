#pragma once
// Scores one `ttool scan` WORKDIR against the renderer's exact cameras of the same capture.
#include <filesystem>
#include <string>
#include <vector>

#include "ttool/core/colmap_model.hpp"

namespace ttool::bench {

struct CaptureRow {
  std::string tool;
  std::size_t photos = 0, registered = 0;
  // (scanned length / true length) - 1, from the similarity between the scanned and true camera
  // centres: the scale error a length measured in the scan carries.
  double scale_error_pct = 0.0;
  double scan_ci_half_pct = 0.0;  // the scan's own 95 % interval on its scale, half width
  double centre_error_mm = 0.0;   // mean camera-centre error in the board frame, no alignment
  double shape_error_mm = 0.0;    // the same after the best similarity: SfM's own accuracy
  int corners_used = 0;
  double board_rms_mm = 0.0;
  double seconds = 0.0;
};

CaptureRow evaluate_capture(const std::string& tool, const SparseModel& truth, const std::filesystem::path& scan_dir,
                            double seconds);
void print_capture_row(const CaptureRow& row);
void print_capture_table(const std::vector<CaptureRow>& rows, const std::string& setup);

}  // namespace ttool::bench
