#pragma once
// `ttool scan`: photos of a tool head on a marker board to COLMAP cameras in the board's metric
// frame. Writes WORKDIR/sparse/ (COLMAP text model, mm, board frame) and WORKDIR/scan.json
// (docs/formats/scan-json.md); COLMAP's scratch goes to WORKDIR/colmap/.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ttool/core/colmap_model.hpp"
#include "ttool/scale/board_bundle.hpp"
#include "ttool/scale/scale_estimate.hpp"
#include "ttool/scan/board_check.hpp"
#include "ttool/scan/board_pairs.hpp"
#include "ttool/scan/camera_check.hpp"
#include "ttool/scan/image_set.hpp"
#include "ttool/scan/sfm.hpp"

namespace ttool::scan {

struct ScanOptions {
  std::filesystem::path images;                 // folder of photos
  std::optional<std::filesystem::path> board;   // board.yaml; without it the model has no scale
  std::optional<std::filesystem::path> camera;  // OpenCV calibration YAML (camera_io.hpp)
  bool refine_camera = false;                   // refine the calibration in bundle adjustment
  bool fisheye = false;                         // self-calibrate OPENCV_FISHEYE
  std::filesystem::path workdir;
  SfmOptions sfm;                               // its camera setup is filled from the fields above
  ImageCheckOptions image_checks;
  BoardCheckOptions board_check;
  // With a board and a calibration, the automatic matcher matches only photos taken from nearby
  // directions (board_pairs.hpp); otherwise it matches exhaustively.
  PairPlanOptions pair_plan;
  // Registered cameras that miss the board's corners are moved where the board puts them
  // (camera_check.hpp). When most miss them, the model is wrong and the mapper runs again, up to
  // this many runs in all.
  CameraCheckOptions camera_check;
  int mapper_runs = 3;
  scale::ScaleOptions scale;
  // Refine the metric cameras against the board held at its printed geometry (board_bundle.hpp);
  // empty to keep SfM's cameras as the similarity moved them.
  std::optional<scale::BoardBundleOptions> board_bundle = scale::BoardBundleOptions{};
  double tool_length_mm = 250.0;                // the length whose implied error is reported
  int min_registered = 3;                       // fewer registered photos is fatal
  double min_registered_fraction = 0.5;         // and so is registering less than this fraction
};

struct ScanResult {
  nlohmann::json report;                        // what scan.json holds
  SparseModel model;                            // as written to WORKDIR/sparse
  std::optional<scale::ScaleEstimate> scale;    // empty without a board
  std::optional<scale::BoardBundleReport> bundle;
  std::optional<scale::ScaleEstimate> after_bundle;  // the board fit on the refined cameras
  std::vector<std::string> warnings;
};

// Checks the photos, looks for the board, runs COLMAP, scales the model and writes the outputs.
// Every failure is a ttool::Error of one sentence; on failure WORKDIR/sparse and scan.json are
// left as they were.
ScanResult run_scan(const ScanOptions& options);

// Replaces WORKDIR/sparse by `model` (text) so that readers see the old folder or the whole new one.
void write_sparse_folder(const SparseModel& model, const std::filesystem::path& workdir);

}  // namespace ttool::scan
