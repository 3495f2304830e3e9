#pragma once
// Structure from motion with COLMAP 3.8 on the CPU: feature extraction, matching and mapping,
// then the model read back. docs/scan.md explains every option and failure.
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ttool/core/camera.hpp"
#include "ttool/core/colmap_model.hpp"

namespace ttool::scan {

// Board: only the pairs in SfmOptions::pairs (COLMAP's matches_importer), which the scan plans
// from where the board puts each camera (board_pairs.hpp).
enum class Matcher { Automatic, Exhaustive, Sequential, Board };
// "auto", "exhaustive", "sequential", "board"; throws ttool::Error naming `source` for other names.
Matcher parse_matcher(const std::string& name, const std::string& source = "--matcher");

struct CameraSetup {
  // Known intrinsics (from a calibration file) for every photo; self-calibrated when empty.
  std::optional<Camera> calibration;
  std::string calibration_source;   // the file, for messages and scan.json
  bool refine = false;              // let bundle adjustment refine the known focal length and distortion
  bool fisheye = false;             // self-calibrate OPENCV_FISHEYE instead of OPENCV
};

struct SfmOptions {
  CameraSetup camera;
  std::optional<std::filesystem::path> masks;  // COLMAP mask folder: DIR/NAME.png per photo, 0 = ignore
  Matcher matcher = Matcher::Automatic;
  int exhaustive_max_images = 60;  // Automatic: exhaustive up to this many photos, sequential above
  std::vector<std::pair<std::string, std::string>> pairs;  // Matcher::Board: the photo pairs to match
  // SIFT features per photo. Half COLMAP's 8192: exhaustive matching of 40 photos of a tool on a
  // board then takes 220 s instead of about 400 s on 2 cores, for the same model (docs/benchmarks.md).
  int max_features = 4096;
  int max_image_size = 3200;        // photos are downscaled inside COLMAP to this long side
  int threads = -1;                 // -1: all cores
  int random_seed = 0;              // COLMAP's RANSAC seed, fixed so reruns agree
  std::string colmap;               // executable; empty finds it (find_colmap)
  bool progress = true;             // progress bars on stderr
  // Run COLMAP with its own defaults (one SIMPLE_RADIAL camera per photo, exhaustive matching,
  // nothing fixed): the comparison baseline of the benchmark. Only use_gpu 0 is passed.
  bool colmap_defaults = false;
};

struct SfmResult {
  SparseModel model;                              // the largest model, in COLMAP's units
  std::vector<std::vector<std::string>> models;   // image names per model, largest first; models that
                                                  // only repeat photos of a larger one are left out
  std::vector<std::string> unregistered;          // photos in no model at all
  std::vector<std::string> outside_chosen_model;  // photos not in the chosen (largest) model
  std::string matcher;                            // "exhaustive", "sequential" or "board"
  std::size_t pairs_matched = 0;                  // image pairs handed to COLMAP's matcher
  std::string camera_model;                       // the COLMAP camera model used
  std::string colmap_version;                     // first line of `colmap -h`
};

// Runs COLMAP on `names` (relative to `images_dir`) with all scratch files in `scratch`
// (database.db, sparse/N, logs/). An earlier database there is replaced. Throws ttool::Error with
// the log's path when a COLMAP command fails or no model comes out.
SfmResult run_sfm(const std::filesystem::path& images_dir, const std::vector<std::string>& names,
                  const std::filesystem::path& scratch, const SfmOptions& options = {});

// Runs COLMAP's mapper again on the features and matches run_sfm left in `scratch`, with
// options.random_seed, and returns `previous` with the new models. The multi-threaded mapper can
// settle on a wrong model (camera_check.hpp); another run usually does not.
SfmResult remap_sfm(const std::filesystem::path& images_dir, const std::vector<std::string>& names,
                    const std::filesystem::path& scratch, const SfmOptions& options, SfmResult previous);

}  // namespace ttool::scan
