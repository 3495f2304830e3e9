#pragma once
// Scores one `ttool scan` WORKDIR against the renderer's exact cameras of the same capture.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ttool/core/camera.hpp"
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

// The library model a `ttool scan --tool` wrote against the catalogue model it was rendered from,
// both in the canonical frame. The truth is cut where the stand hid it (bits: z = hidden length;
// discs: the insert depth above the lowest tooth, along the scan's up) before it is compared.
struct MeshRow {
  std::string tool;
  bool ok = false;
  std::string failure;          // why there is no model (the scan's last error line)
  double iou_mean = 0.0, iou_min = 0.0;  // after the ICP alignment of compare_meshes (shape)
  double iou_stored_mean = 0.0;          // as stored: canonical frame, no alignment
  // How far the stored canonical frame is from the truth's (the ICP alignment): the turn of the
  // tool axis (z; bars and bits) or arbor axis (discs), and where the scan's origin lands.
  double frame_tilt_deg = 0.0, frame_offset_mm = 0.0;
  double chamfer_mm = 0.0, hausdorff_mm = 0.0;
  double length_error_mm = 0.0, diameter_error_mm = 0.0;
  double scanned_length_mm = 0.0, truth_length_mm = 0.0;
  double scanned_diameter_mm = 0.0, truth_diameter_mm = 0.0;
  double stand_cut_mm = 0.0;
  std::size_t triangles = 0;
  double seconds = 0.0;  // the whole `ttool scan`
};

struct MeshScoring {
  std::optional<Camera> camera;  // TTool's onboard camera, for the silhouettes
  int views = 100;
  double hidden_length_mm = 25.0;  // bits: shank in the stand; discs: lowest tooth's depth in the slot
};

MeshRow evaluate_mesh(const std::string& tool, const std::filesystem::path& truth_library,
                      const std::filesystem::path& scan_library, const std::filesystem::path& scan_dir,
                      const MeshScoring& scoring, double seconds);
void print_mesh_row(const MeshRow& row);
void print_mesh_table(const std::vector<MeshRow>& rows, const std::string& setup);

}  // namespace ttool::bench
