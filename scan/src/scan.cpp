#include "ttool/scan/scan.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>

#include "ttool/core/atomic_file.hpp"
#include "ttool/core/camera_io.hpp"
#include "ttool/core/error.hpp"
#include "ttool/scale/board_yaml.hpp"
#include "ttool/scan/checked_model.hpp"
#include "ttool/scan/colmap_process.hpp"
#include "ttool/scan/model_scale.hpp"

namespace ttool::scan {

namespace fs = std::filesystem;

namespace {

// A scan never writes into a tool library: its outputs are work files for the mesh stage.
void refuse_library_workdir(const fs::path& workdir) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(workdir), ec);
  if (ec) p = fs::absolute(workdir);
  for (; !p.empty(); p = p.parent_path()) {
    if (fs::exists(p / "library.json")) {
      throw Error(fmt::format("--out {} lies inside the tool library {}; scan into a work folder outside any library "
                              "(the mesh stage adds the finished model to the library).",
                              workdir.string(), p.string()));
    }
    if (p == p.parent_path()) break;
  }
}

Camera calibration_for(const fs::path& file, int width, int height, std::vector<std::string>& warnings) {
  const Camera cam = read_opencv_camera_yaml(file);
  if (cam.width() == width && cam.height() == height) return cam;
  const double a = static_cast<double>(cam.width()) / cam.height();
  const double b = static_cast<double>(width) / height;
  if (std::abs(a - b) > 1e-3) {
    throw Error(fmt::format("the calibration {} is for {}x{} images but the photos are {}x{}, another aspect ratio; "
                            "calibrate the camera at the photos' size or leave out --camera to self-calibrate.",
                            file.string(), cam.width(), cam.height(), width, height));
  }
  warnings.push_back(fmt::format("the calibration {} is for {}x{}; it is rescaled to the photos' {}x{}",
                                 file.string(), cam.width(), cam.height(), width, height));
  return cam.resized(width, height);
}

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s;
}

std::string models_text(const std::vector<std::vector<std::string>>& models) {
  std::string s;
  for (std::size_t i = 0; i < models.size(); ++i) s += fmt::format("{}model {}: {}", i ? "; " : "", i + 1, join(models[i]));
  return s;
}

// The board's pairs when they can be used, else empty with the reason in `why_not`.
std::optional<PairPlan> plan_board_pairs(const std::vector<std::string>& names, const BoardCheck& check,
                                         const scale::Board& board, const std::optional<Camera>& calibration,
                                         const PairPlanOptions& options, std::string& why_not) {
  if (!calibration) {
    why_not = "the board places the cameras only with a calibration (--camera)";
    return std::nullopt;
  }
  for (const auto& n : names)
    if (n.find(' ') != std::string::npos) {
      why_not = fmt::format("the photo name '{}' holds a space, which COLMAP's pair list cannot", n);
      return std::nullopt;
    }
  std::map<std::string, std::string> not_placed;
  PairPlan plan = plan_pairs(names, board_views(check.detections, board, *calibration, {}, &not_placed), options);
  const int n = static_cast<int>(names.size());
  if (plan.posed < 3 || 2 * plan.posed < n) {
    why_not = fmt::format("the board placed only {} of the {} photos' cameras", plan.posed, n);
    if (!not_placed.empty()) {
      why_not += fmt::format(" ({}: {})", not_placed.begin()->first, not_placed.begin()->second);
    }
    return std::nullopt;
  }
  return plan;
}

}  // namespace

void write_sparse_folder(const SparseModel& model, const fs::path& workdir) {
  const fs::path target = workdir / "sparse";
  const fs::path fresh = workdir / ".sparse.new";
  const fs::path old = workdir / ".sparse.old";
  fs::remove_all(fresh);
  fs::remove_all(old);
  write_sparse_model_text(model, fresh);
  if (fs::exists(target)) fs::rename(target, old);
  fs::rename(fresh, target);
  fs::remove_all(old);
}

ScanResult run_scan(const ScanOptions& o) {
  if (o.workdir.empty()) throw Error("--out is empty; name a work folder for the scan, e.g. --out scans/drill.");
  refuse_library_workdir(o.workdir);
  find_colmap(o.sfm.colmap);  // before any work, so a missing COLMAP costs nothing
  ScanResult result;
  auto warn = [&](const std::string& w) {
    spdlog::warn("{}", w);
    result.warnings.push_back(w);
  };

  // Inputs first, so a typo fails before minutes of COLMAP.
  std::optional<scale::Board> board;
  if (o.board) board = scale::read_board_yaml(*o.board);
  // The board check comes before the count check: a wrong board.yaml is the likelier fault.
  ImageCheckOptions first_checks = o.image_checks;
  first_checks.min_images = 1;
  const ImageSet photos = check_images(o.images, first_checks);
  for (const auto& r : photos.rejected) warn(fmt::format("{} skipped: {}", r.image, r.reason));
  for (const auto& w : photos.warnings) warn(w);
  std::vector<std::string> names;
  for (const auto& p : photos.usable) names.push_back(p.name);

  SfmOptions sfm = o.sfm;
  sfm.camera.refine = o.refine_camera;
  sfm.camera.fisheye = o.fisheye;
  if (o.camera) {
    std::vector<std::string> cam_warnings;
    sfm.camera.calibration = calibration_for(*o.camera, photos.usable.front().width, photos.usable.front().height, cam_warnings);
    sfm.camera.calibration_source = o.camera->string();
    for (const auto& w : cam_warnings) warn(w);
  }

  std::optional<BoardCheck> board_check;
  if (board) {
    spdlog::info("looking for the board of {} in {} photos", o.board->string(), names.size());
    board_check = check_board_in_photos(o.images, names, *board, o.board->string(), o.board_check);
    const int without = static_cast<int>(names.size()) - board_check->photos_with_markers;
    if (without > 0) warn(fmt::format("{} of the {} photos show no marker of the board", without, names.size()));
  }
  require_min_images(photos, o.image_checks);
  if (!board) {
    warn("NO SCALE: no --board was given, so the model is in COLMAP's arbitrary units, not millimetres; print a board "
         "with `ttool board`, photograph the tool on it and scan again with --board board.yaml");
  }

  std::optional<PairPlan> pair_plan;
  if (sfm.matcher == Matcher::Board || (sfm.matcher == Matcher::Automatic && board && !sfm.colmap_defaults)) {
    std::string why_not = "there is no --board to place the cameras";
    if (board) pair_plan = plan_board_pairs(names, *board_check, *board, sfm.camera.calibration, o.pair_plan, why_not);
    if (pair_plan) {
      sfm.matcher = Matcher::Board;
      sfm.pairs = pair_plan->pairs;
      spdlog::info("matching {} of the {} photo pairs: the board placed {} of {} cameras{}", pair_plan->pairs.size(),
                   names.size() * (names.size() - 1) / 2, pair_plan->posed, names.size(),
                   pair_plan->unposed ? "; the others are matched with every photo" : "");
    } else if (sfm.matcher == Matcher::Board) {
      throw Error(fmt::format("--matcher board cannot choose the pairs: {}; use --matcher auto.", why_not));
    } else {
      spdlog::info("matching every pair of photos: {}", why_not);
    }
  }

  fs::create_directories(o.workdir);
  SfmResult sfm_result = run_sfm(o.images, names, o.workdir / "colmap", sfm);
  std::size_t registered = sfm_result.model.images.size();
  const bool several = sfm_result.models.size() > 1;
  if (static_cast<int>(registered) < o.min_registered ||
      static_cast<double>(registered) < o.min_registered_fraction * static_cast<double>(names.size())) {
    throw Error(fmt::format("only {} of the {} photos were registered by COLMAP (not registered: {}){}; take more "
                            "photos with overlap between neighbours (every part in 3 or more photos), without "
                            "motion blur, and with texture in view.",
                            registered, names.size(), join(sfm_result.outside_chosen_model),
                            several ? fmt::format("; the photos fell into {} separate models ({})", sfm_result.models.size(),
                                                  models_text(sfm_result.models))
                                    : ""));
  }
  if (several) {
    warn(fmt::format("COLMAP built {} separate models and the largest is used ({}); photos bridging the gaps would "
                     "join them",
                     sfm_result.models.size(), models_text(sfm_result.models)));
  }
  if (!sfm_result.outside_chosen_model.empty()) {
    warn(fmt::format("{} of the {} photos were not registered: {}", sfm_result.outside_chosen_model.size(),
                     names.size(), join(sfm_result.outside_chosen_model)));
  }

  nlohmann::json scale_json = nullptr;
  nlohmann::json board_json = nullptr;
  nlohmann::json reposed = nlohmann::json::array();
  nlohmann::json left_out = nlohmann::json::array();
  int mapper_runs = 1;
  if (board) {
    CheckedModel checked = scale_and_check_model(sfm_result, sfm, o, names, *board, *board_check, warn);
    mapper_runs = checked.mapper_runs;
    reposed = std::move(checked.reposed);
    left_out = std::move(checked.left_out);
    const ModelScale& ms = checked.scale;
    result.model = ms.metric;
    registered = result.model.images.size();  // the mapper may have run again, and photos may be left out
    result.scale = ms.estimate;
    result.bundle = ms.bundle;
    result.after_bundle = ms.after_bundle;
    const auto& e = ms.estimate;
    scale_json = {{"mm_per_unit", e.mm_per_unit},
                  {"ci_low", e.ci_low},
                  {"ci_high", e.ci_high},
                  {"confidence", e.confidence},
                  {"relative_half_width", e.relative_half_width()},
                  {"rms_mm", e.rms_mm},
                  {"pixel_sigma_px", e.pixel_sigma},
                  {"corners_observed", e.corners_observed},
                  {"corners_triangulated", e.corners_triangulated},
                  {"corners_used", e.corners_used},
                  {"outlier_ids", e.outlier_ids},
                  {"residuals_mm", e.residuals_mm},
                  {"tool_length_mm", o.tool_length_mm},
                  {"tool_length_error_mm", e.length_error_mm(o.tool_length_mm)}};
    if (ms.bundle && ms.after_bundle) {
      const auto& b = *ms.bundle;
      const auto& a = *ms.after_bundle;
      scale_json["board_bundle"] = {{"iterations", b.iterations},
                                    {"point_observations", b.point_observations},
                                    {"board_observations", b.board_observations},
                                    {"observations_dropped", b.observations_dropped},
                                    {"point_rms_px_before", b.point_rms_px_before},
                                    {"point_rms_px_after", b.point_rms_px_after},
                                    {"board_rms_px_before", b.board_rms_px_before},
                                    {"board_rms_px_after", b.board_rms_px_after}};
      scale_json["after_bundle"] = {{"mm_per_unit", a.mm_per_unit},
                                    {"ci_low", a.ci_low},
                                    {"ci_high", a.ci_high},
                                    {"relative_half_width", a.relative_half_width()},
                                    {"rms_mm", a.rms_mm},
                                    {"pixel_sigma_px", a.pixel_sigma},
                                    {"corners_used", a.corners_used},
                                    {"residuals_mm", a.residuals_mm},
                                    {"tool_length_error_mm", a.length_error_mm(o.tool_length_mm)}};
    }
    board_json = {{"file", o.board->string()},
                  {"layout", std::string(scale::to_string(board->spec.layout))},
                  {"dictionary", board->spec.dictionary},
                  {"photos_with_markers", board_check->photos_with_markers},
                  {"registered_photos_with_corners", ms.photos_with_corners},
                  {"layout_misfit", board_check->layout_residual}};
  } else {
    result.model = sfm_result.model;
  }

  nlohmann::json rejected = nlohmann::json::array();
  for (const auto& r : photos.rejected) rejected.push_back({{"image", r.image}, {"reason", r.reason}});
  nlohmann::json models = nlohmann::json::array();
  for (const auto& m : sfm_result.models) models.push_back(m);
  nlohmann::json cameras = nlohmann::json::array();
  for (const auto& [id, cam] : result.model.cameras) cameras.push_back(format_colmap_camera_line(id, cam));
  std::string camera_source = "self-calibrated";
  if (o.camera) camera_source = fmt::format("{} ({})", o.camera->string(), o.refine_camera ? "refined" : "held fixed");
  result.report = {
      {"format", "ttool-scan"},
      {"version", 1},
      {"images_dir", o.images.string()},
      {"images", {{"found", photos.found}, {"usable", names.size()}, {"registered", registered}}},
      {"rejected", rejected},
      {"unregistered", sfm_result.outside_chosen_model},
      {"reposed_from_board", reposed},
      {"left_out", left_out},
      {"models", models},
      {"warnings", result.warnings},
      {"camera", {{"source", camera_source}, {"colmap_model", sfm_result.camera_model}, {"cameras_txt", cameras}}},
      {"colmap", {{"version", sfm_result.colmap_version}, {"matcher", sfm_result.matcher},
                  {"pairs_matched", sfm_result.pairs_matched},
                  {"photos_placed_by_board", pair_plan ? pair_plan->posed : 0},
                  {"max_features", o.sfm.max_features}, {"mapper_runs", mapper_runs},
                  {"random_seed", sfm.random_seed}, {"logs", "colmap/logs"}}},
      {"metric", board.has_value()},
      {"units", board ? "mm" : "arbitrary (no scale)"},
      {"frame", board ? "board: origin at the board's top-left corner, x along columns, y down the rows, board plane z = 0"
                      : "COLMAP's arbitrary frame"},
      {"board", board_json},
      {"scale", scale_json},
      {"sparse", "sparse"},
  };
  write_sparse_folder(result.model, o.workdir);
  write_file_atomic(o.workdir / "scan.json", result.report.dump(2) + "\n");
  return result;
}

}  // namespace ttool::scan
