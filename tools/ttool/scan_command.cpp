// `ttool scan`: photos of a tool head on a marker board to COLMAP cameras in the board's metric
// frame (docs/scan.md); WORKDIR/sparse and WORKDIR/scan.json are what the mesh stage reads.
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "mesh_stage_options.hpp"
#include "ttool/core/error.hpp"
#include "ttool/scan/scan.hpp"

namespace ttool::cli {

void register_scan(CLI::App& app) {
  CLI::App* command = app.add_subcommand("scan", "Photos on a marker board to metric COLMAP cameras (WORKDIR/sparse, scan.json)");
  struct Options {
    std::string images;
    std::string board;
    std::string camera;
    bool refine_camera = false;
    bool fisheye = false;
    std::string masks;
    std::string out;
    std::string matcher = "auto";
    int max_features = scan::SfmOptions{}.max_features;
    double pair_angle = scan::PairPlanOptions{}.max_angle_deg;
    int max_image_size = scan::SfmOptions{}.max_image_size;
    int threads = -1;
    double tool_length = scan::ScanOptions{}.tool_length_mm;
    std::string colmap;
    bool no_progress = false;
    bool no_board_bundle = false;
  };
  auto o = std::make_shared<Options>();
  auto mesh_options = std::make_shared<MeshStageCliOptions>();
  command->add_option("IMAGES", o->images, "Folder of photos (.jpg .png .tif ...)")->required();
  command->add_option("--board", o->board, "board.yaml of the printed board (from `ttool board`); without it the model has no scale");
  command->add_option("--camera", o->camera, "OpenCV calibration YAML of the camera; self-calibrated when absent");
  command->add_flag("--refine-camera", o->refine_camera, "Let bundle adjustment refine the --camera focal length and distortion");
  command->add_flag("--fisheye", o->fisheye, "Self-calibrate an OPENCV_FISHEYE lens instead of OPENCV");
  command->add_option("--masks", o->masks, "Folder of masks: NAME.png per photo (e.g. a.jpg.png), black = ignore");
  command->add_option("--out", o->out, "Work folder: sparse/, scan.json and COLMAP's scratch in colmap/")->required();
  command->add_option("--matcher", o->matcher, "auto, exhaustive, sequential or board (auto: with --board and --camera, board: only photos seen from within --pair-angle of each other; else exhaustive up to 60 photos)")->capture_default_str();
  command->add_option("--pair-angle", o->pair_angle, "Board matcher: match photos whose views of the tool differ by at most this (degrees)")->capture_default_str();
  command->add_option("--max-features", o->max_features, "SIFT features per photo")->capture_default_str();
  command->add_option("--max-image-size", o->max_image_size, "COLMAP downscales photos to this long side")->capture_default_str();
  command->add_option("--threads", o->threads, "Threads for COLMAP (-1: all cores)")->capture_default_str();
  command->add_option("--tool-length", o->tool_length, "Length in mm whose implied scale error is reported")->capture_default_str();
  command->add_option("--colmap", o->colmap, "COLMAP executable (default: $TTOOL_COLMAP, else colmap on PATH)");
  command->add_flag("--no-progress", o->no_progress, "No progress bars");
  add_mesh_stage_options(command, *mesh_options, /*required=*/false);
  command->add_flag("--no-board-bundle", o->no_board_bundle,
                    "Keep COLMAP's cameras as the board similarity moved them (skip refining them against the board)");
  command->footer(
      "Examples:\n"
      "  ttool scan photos/ --board board/board.yaml --out scans/drill\n"
      "  ttool scan photos/ --board board/board.yaml --camera calib.yml --out scans/drill\n"
      "  ttool scan photos/ --out scans/test        (no board: reconstructs without scale)\n"
      "  ttool scan photos/ --board board/board.yaml --camera calib.yml --out scans/drill \\\n"
      "      --tool twist_drill_bit_8_120 --library lib --hidden-length 25   (the one command: into the library)\n"
      "Errors and their fixes: docs/scan.md.");
  on_run(command, [o, mesh_options] {
    const bool into_library = !mesh_options->tool.empty() || !mesh_options->library.empty();
    if (into_library && (mesh_options->tool.empty() || mesh_options->library.empty())) {
      throw Error("--tool and --library go together: give both to put the scanned tool into a library.");
    }
    if (into_library && o->board.empty()) {
      throw Error("a library model must be in millimetres, so --tool needs --board board.yaml (made by `ttool board`).");
    }
    scan::ScanOptions s;
    s.images = o->images;
    if (!o->board.empty()) s.board = o->board;
    if (!o->camera.empty()) s.camera = o->camera;
    if (o->refine_camera && o->camera.empty()) throw Error("--refine-camera needs --camera FILE: there is no calibration to refine.");
    if (o->fisheye && !o->camera.empty()) throw Error("--fisheye picks the self-calibrated lens model, and --camera already gives one; use only one of them.");
    s.refine_camera = o->refine_camera;
    s.fisheye = o->fisheye;
    s.workdir = o->out;
    if (!o->masks.empty()) s.sfm.masks = o->masks;
    s.sfm.matcher = scan::parse_matcher(o->matcher);
    if (s.sfm.matcher == scan::Matcher::Board && (o->board.empty() || o->camera.empty())) {
      throw Error("--matcher board places the cameras from the board through the calibration, so it needs --board and "
                  "--camera; use --matcher auto or exhaustive.");
    }
    if (!(o->pair_angle > 0.0 && o->pair_angle <= 180.0)) throw Error(fmt::format("--pair-angle {} is not an angle between 0 and 180 degrees; use e.g. 50.", o->pair_angle));
    s.pair_plan.max_angle_deg = o->pair_angle;
    if (o->max_features < 100) throw Error(fmt::format("--max-features {} is too few for matching; use 1000 or more.", o->max_features));
    s.sfm.max_features = o->max_features;
    s.sfm.max_image_size = o->max_image_size;
    s.sfm.threads = o->threads;
    s.sfm.colmap = o->colmap;
    s.sfm.progress = !o->no_progress;
    if (!(o->tool_length > 0.0)) throw Error("--tool-length must be a positive length in mm, e.g. 250.");
    s.tool_length_mm = o->tool_length;
    if (o->no_board_bundle) s.board_bundle.reset();
    const auto start = std::chrono::steady_clock::now();
    const scan::ScanResult r = scan::run_scan(s);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto& images = r.report["images"];
    std::printf("registered %d of %d usable photos (%d found) in %.1f s\n", images["registered"].get<int>(),
                images["usable"].get<int>(), images["found"].get<int>(), seconds);
    if (r.scale) {
      const auto& e = *r.scale;
      std::printf("scale %.6g mm per COLMAP unit, %.0f %% interval [%.6g, %.6g] (+-%.4f %%); board residual RMS %.3f mm "
                  "over %d corners\n",
                  e.mm_per_unit, 100.0 * e.confidence, e.ci_low, e.ci_high, 100.0 * e.relative_half_width(), e.rms_mm,
                  e.corners_used);
      if (r.bundle && r.after_bundle) {
        const auto& b = *r.bundle;
        const auto& a = *r.after_bundle;
        std::printf("cameras refined against the board: board corners %.3f -> %.3f px RMS, SfM points %.3f -> %.3f px; "
                    "board refit %+.4f %% (+-%.4f %%), residual RMS %.3f mm\n",
                    b.board_rms_px_before, b.board_rms_px_after, b.point_rms_px_before, b.point_rms_px_after,
                    100.0 * (a.mm_per_unit - 1.0), 100.0 * a.relative_half_width(), a.rms_mm);
      }
      const auto& final_fit = r.after_bundle ? *r.after_bundle : e;
      std::printf("a %.0f mm tool length is uncertain by about +-%.3f mm\n", s.tool_length_mm,
                  final_fit.length_error_mm(s.tool_length_mm));
    } else {
      std::fprintf(stderr,
                   "\n*** WARNING: NO SCALE. The model is in COLMAP's arbitrary units, not millimetres. ***\n"
                   "*** Scan the tool on a printed board (ttool board) with --board board.yaml.      ***\n\n");
    }
    if (!r.warnings.empty()) std::printf("%zu warnings (listed in scan.json)\n", r.warnings.size());
    std::printf("wrote %s/sparse (%s) and %s/scan.json\n", o->out.c_str(), r.scale ? "mm, board frame" : "no scale",
                o->out.c_str());
    if (!into_library) return 0;
    mesh_options->no_progress = o->no_progress;
    scan::MeshStageOptions m = to_mesh_stage_options(*mesh_options);
    m.workdir = o->out;
    m.images = o->images;
    m.board = o->board;
    return run_mesh_stage_and_print(m, *mesh_options);
  });
}

}  // namespace ttool::cli
