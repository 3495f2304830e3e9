// Synthetic captures of catalogue tools (rendered with TTool's lens on a 4:3 sensor) through the
// whole `ttool scan`: registered photos, the scale error against the renderer's exact cameras,
// the camera-centre error in the board frame, and the wall time. With --mesh the same `ttool scan`
// goes on into a scratch library (--tool, with the stand's height and the shank's depth in it as a
// user measures them) and the library model is scored against the catalogue model: silhouette
// IoU over 100 views of TTool's camera, Chamfer, length and diameter. docs/benchmarks.md records it.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "bench_machine.hpp"
#include "capture_eval.hpp"
#include "ttool/core/camera_io.hpp"
#include "ttool/core/colmap_model.hpp"
#include "ttool/core/error.hpp"
#include "ttool/mesh/parametric/typology_registry.hpp"

namespace fs = std::filesystem;

namespace {

struct Settings {
  std::vector<std::string> tools{"twist_drill_bit_32_165", "self_feeding_bit_40_90", "circular_saw_blade_makita_190"};
  int width = 1600, height = 1200;
  std::vector<int> ring_views{14, 14, 12};
  std::vector<int> ring_elevations{25, 45, 65};
  int spp = 16;
  std::string work = std::string(TTOOL_BINARY_DIR) + "/bench-scan-capture";
  std::string data;
  std::string extra_scan_args;
  bool rerender = false;
  bool mesh = false;
  // The stand of the capture recipe: what a user would measure with a calliper and give to
  // `ttool scan` (--stand-height, --hidden-length). The renderer uses the same numbers.
  double stand_height_mm = 30.0;
  double stand_insert_mm = 25.0;
};

// Runs `command`, its output to `log`; returns the exit code.
int run(const std::string& command, const fs::path& log) {
  const std::string line = fmt::format("{} > '{}' 2>&1", command, log.string());
  return std::system(line.c_str());
}

// The last line of a log that starts with "error:", for the table when a scan fails.
std::string last_error(const fs::path& log) {
  std::ifstream in(log);
  std::string line, error = "see " + log.string();
  while (std::getline(in, line)) {
    if (line.rfind("error:", 0) == 0) error = line.substr(6);
  }
  return error;
}

void run_or_throw(const std::string& command, const fs::path& log) {
  const std::string line = fmt::format("{} > '{}' 2>&1", command, log.string());
  if (std::system(line.c_str()) != 0) {
    throw ttool::Error(fmt::format("`{}` failed; its output is in {}.", command, log.string()));
  }
}

// TTool's onboard lens cropped to its central 4:3 part (960x720) and resized to the capture size:
// the lens model stays exact (Camera::cropped / resized), only the sensor changes.
std::string capture_recipe(const Settings& s, const std::string& board_yaml) {
  std::string rings;
  for (std::size_t i = 0; i < s.ring_views.size(); ++i) {
    rings += fmt::format("    - {{elevation_deg: {}, views: {}}}\n", s.ring_elevations[i], s.ring_views[i]);
  }
  int count = 0;
  for (int v : s.ring_views) count += v;
  std::string tools;
  for (const auto& t : s.tools) tools += (tools.empty() ? "" : ", ") + t;
  return fmt::format(R"(format_version: 1
kind: capture
name: capture_bench
seed: 11
count: {count}
tools: [{tools}]
camera:
  calibration: {data}/ttool/calibration_orange_A_1280_720_r.yml
output:
  crop: [160, 0, 960, 720]
  size: [{w}, {h}]
  format: jpg
  jpeg_quality: 92
render:
  samples_per_pixel: {spp}
  max_bounces: 8
lighting:
  hdri_folder: {data}/hdri
  procedural_probability: 0.3
  intensity: [0.8, 1.3]
  temperature_k: [4500, 6500]
  rotation_deg: [0, 360]
tool_finish: {{bare_steel: 0.6, black_oxide: 0.25, chrome: 0.15, painted: 0}}
split:
  validation_fraction: 0
writers: {{bop: true, classify: false, coco: false}}
capture:
  board: {board}
  rings:
{rings}  distance_mm: [380, 460]
  aim_jitter_mm: 8
  roll_jitter_deg: 2
  stand_height_mm: {stand_height}
  stand_insert_mm: {stand_insert}
)",
                     fmt::arg("count", count * static_cast<int>(s.tools.size())), fmt::arg("tools", tools),
                     fmt::arg("data", s.data), fmt::arg("w", s.width), fmt::arg("h", s.height),
                     fmt::arg("spp", s.spp), fmt::arg("board", board_yaml), fmt::arg("rings", rings),
                     fmt::arg("stand_height", s.stand_height_mm), fmt::arg("stand_insert", s.stand_insert_mm));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Synthetic captures through `ttool scan`: registration, scale error, centre error, time"};
  Settings s;
  bool quick = false;
  std::string ttool_exe = TTOOL_EXE;
  app.add_flag("--quick", quick, "24 photos of 640x480 at 8 spp (a smoke run); default 40 of 1600x1200");
  app.add_option("--tools", s.tools, "Catalogue tool ids, one capture each")->delimiter(',')->capture_default_str();
  std::vector<std::string> mesh_tools;
  app.add_option("--mesh-tool", mesh_tools,
                 "ID=FILE,TIP: a tool that is not in the catalogue (e.g. a real scanned mesh), imported with "
                 "`library add-mesh FILE --id ID --units m --typology T --canonical-frame TIP` (T: the typology "
                 "ID starts with; TIP: the file's axis towards the tip, e.g. +x); list its ID in --tools too")
      ->allow_extra_args(false);
  std::vector<std::string> plate_args;
  app.add_option("--plate", plate_args,
                 "ID=MM: a flat tool's thickness as a user measures it with a calliper, passed to its scan as "
                 "--plate-thickness MM (e.g. circular_saw_blade_makita_190=1.4)")
      ->allow_extra_args(false);
  std::vector<std::string> ring_args;
  app.add_option("--rings", ring_args,
                 "Rings of photos as ELEVATION_DEG:VIEWS, comma-separated (default 25:14,45:14,65:12; --quick 25:8,45:8,65:8)")
      ->delimiter(',');
  app.add_option("--spp", s.spp, "Samples per pixel of the renders")->capture_default_str();
  app.add_option("--work", s.work, "Scratch folder (renders are reused when their recipe is unchanged)")
      ->capture_default_str();
  app.add_option("--data", s.data, "shared/data folder (default: $TTOOL_REAL_DATA, else ../shared/data)");
  app.add_option("--scan-args", s.extra_scan_args, "Extra arguments for every `ttool scan`");
  std::string extra_mesh_args;
  app.add_option("--mesh-args", extra_mesh_args, "With --mesh: extra mesh-stage arguments (e.g. \"--voxel 0.5\")");
  app.add_option("--ttool", ttool_exe, "The ttool executable")->capture_default_str();
  app.add_flag("--rerender", s.rerender, "Render again even when the renders exist");
  app.add_flag("--mesh", s.mesh,
               "Go on into a scratch library (ttool scan --tool) and score the model against the catalogue's");
  bool reuse_cameras = false;
  app.add_flag("--reuse-cameras", reuse_cameras,
               "With --mesh: run only `ttool mesh` on each tool's scan folder from an earlier run (its time is then the "
               "mesh stage's, not the whole scan's)");
  bool oracle_masks = false;
  app.add_flag("--oracle-masks", oracle_masks,
               "Diagnostic, with --mesh: give the renderer's exact tool masks as the user's masks, to separate the "
               "silhouettes' error from the rest (never a result: ground truth as input)");
  int iou_views = 100;
  app.add_option("--iou-views", iou_views, "Random views of TTool's camera for the silhouette IoU (--mesh)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  std::map<std::string, double> plate_mm;
  for (const auto& a : plate_args) {
    const auto eq = a.find('=');
    char* end = nullptr;
    const double mm = eq == std::string::npos ? 0.0 : std::strtod(a.c_str() + eq + 1, &end);
    if (eq == std::string::npos || !(mm > 0.0) || *end != '\0') {
      std::fprintf(stderr, "error: --plate %s is not ID=MM; give e.g. circular_saw_blade_makita_190=1.4.\n", a.c_str());
      return 1;
    }
    plate_mm[a.substr(0, eq)] = mm;
  }
  if (quick) {
    s.width = 640;
    s.height = 480;
    s.ring_views = {8, 8, 8};
    s.spp = std::min(s.spp, 8);
    s.work += "-quick";
  }
  if (!ring_args.empty()) {
    s.ring_views.clear();
    s.ring_elevations.clear();
    for (const std::string& a : ring_args) {
      int elevation = 0, views = 0;
      char tail = 0;
      if (std::sscanf(a.c_str(), "%d:%d%c", &elevation, &views, &tail) != 2 || elevation < 5 || elevation > 89 || views < 1) {
        std::fprintf(stderr, "error: --rings %s is not ELEVATION_DEG:VIEWS with an elevation of 5–89°; give e.g. 10:10,25:10,45:10,65:10.\n", a.c_str());
        return 1;
      }
      s.ring_elevations.push_back(elevation);
      s.ring_views.push_back(views);
    }
  }
  try {
    if (s.data.empty()) {
      const char* env = std::getenv("TTOOL_REAL_DATA");
      s.data = env ? env : (fs::path(TTOOL_SOURCE_DIR).parent_path() / "shared" / "data").string();
    }
    s.data = fs::absolute(s.data).lexically_normal().string();
    const fs::path work = fs::absolute(s.work);
    fs::create_directories(work / "logs");
    std::printf("machine: %s\n", ttool::bench::machine_description().c_str());

    // What a user has: the library's catalogue tools (ground truth for scoring), a printed board,
    // and the photos. The renders are the photos.
    const fs::path lib = work / "truth_library";
    struct Imported {
      std::string file, tip;
    };
    std::map<std::string, Imported> imported;
    for (const auto& item : mesh_tools) {
      const auto eq = item.find('=');
      const auto comma = item.rfind(',');
      if (eq == std::string::npos || comma == std::string::npos || comma < eq) {
        throw ttool::Error(fmt::format("--mesh-tool {} is not ID=FILE,TIP; write e.g. saber_saw_blade_x=scissors.obj,+x.", item));
      }
      imported[item.substr(0, eq)] = {fs::absolute(item.substr(eq + 1, comma - eq - 1)).string(), item.substr(comma + 1)};
    }
    for (const auto& id : s.tools) {
      if (fs::exists(lib / id / "tool.json")) continue;
      if (auto m = imported.find(id); m != imported.end()) {
        // Posed in its typology's frame, as the scan poses it, so the two models compare.
        const ttool::mesh::Typology* typology = ttool::mesh::typology_of_id(id);
        if (typology == nullptr) throw ttool::Error(fmt::format("--mesh-tool {}: the id starts with no known typology; use one of: {}.", id, ttool::mesh::typology_list()));
        run_or_throw(fmt::format("'{}' library add-mesh '{}' --id {} --units m --typology {} --canonical-frame {} --library '{}'",
                                 ttool_exe, m->second.file, id, typology->name, m->second.tip, lib.string()),
                     work / "logs" / ("add_" + id + ".log"));
        continue;
      }
      run_or_throw(fmt::format("'{}' library add-parametric {} --toolset '{}' --library '{}' --no-tracker-model",
                               ttool_exe, id, (fs::path(TTOOL_SOURCE_DIR) / "recipes/toolsets/ttool-paper.yaml").string(),
                               lib.string()),
                   work / "logs" / ("add_" + id + ".log"));
    }
    if (!fs::exists(work / "board" / "board.yaml")) {
      run_or_throw(fmt::format("'{}' board --layout charuco --rows 7 --cols 5 --square 36 --marker 27 --out '{}'",
                               ttool_exe, (work / "board").string()),
                   work / "logs" / "board.log");
    }
    const std::string recipe = capture_recipe(s, (work / "board" / "board.yaml").string());
    const fs::path recipe_file = work / "capture.yaml";
    const fs::path renders = work / "render";
    std::string old;
    if (fs::exists(recipe_file)) {
      std::ifstream in(recipe_file);
      old.assign(std::istreambuf_iterator<char>(in), {});
    }
    if (s.rerender || old != recipe || !fs::exists(renders / "capture")) {
      std::ofstream(recipe_file) << recipe;
      fs::remove_all(renders);
      const auto start = std::chrono::steady_clock::now();
      run_or_throw(fmt::format("'{}' render --recipe '{}' --library '{}' --out '{}'", ttool_exe, recipe_file.string(),
                               lib.string(), renders.string()),
                   work / "logs" / "render.log");
      std::printf("rendered %zu captures in %.0f s\n", s.tools.size(),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }

    std::vector<ttool::bench::CaptureRow> rows;
    std::vector<ttool::bench::MeshRow> mesh_rows;
    const fs::path scan_library = work / (oracle_masks ? "scan_library_oracle" : "scan_library");
    ttool::bench::MeshScoring scoring;
    scoring.views = iou_views;
    scoring.hidden_length_mm = s.stand_insert_mm;
    if (s.mesh) {
      scoring.camera = ttool::read_opencv_camera_yaml(fs::path(s.data) / "ttool" / "calibration_orange_A_1280_720_r.yml");
    }
    for (std::size_t k = 0; k < s.tools.size(); ++k) {
      const fs::path scene = renders / "capture" / fmt::format("{:06d}", k);
      const ttool::SparseModel truth = ttool::read_sparse_model(scene / "sparse_gt");
      // The user's calibration file: the exact lens, as a careful OpenCV calibration would give.
      const fs::path calib = work / fmt::format("camera_{:06d}.yml", k);
      ttool::write_opencv_camera_yaml(truth.cameras.begin()->second, calib);
      const fs::path out = work / ("scan_" + s.tools[k]);
      const bool reuse = reuse_cameras && s.mesh && fs::exists(out / "scan.json") && fs::exists(out / "sparse");
      if (!reuse) fs::remove_all(out);
      std::string mesh_args;
      if (s.mesh) {
        mesh_args = fmt::format("--tool {} --library '{}' --overwrite --stand-height {} --hidden-length {} {}", s.tools[k],
                                scan_library.string(), s.stand_height_mm, s.stand_insert_mm, extra_mesh_args);
        if (plate_mm.count(s.tools[k])) mesh_args += fmt::format(" --plate-thickness {}", plate_mm.at(s.tools[k]));
      }
      if (s.mesh && oracle_masks) {
        // The renderer's full tool silhouette of image i of scene k is bop/train_pbr/<k>/mask/<i>_000000.png.
        const fs::path masks = work / ("oracle_masks_" + s.tools[k]);
        fs::create_directories(masks);
        for (const auto& entry : fs::directory_iterator(scene / "images")) {
          const std::string name = entry.path().filename().string();
          const fs::path truth_mask = renders / "bop" / "train_pbr" / fmt::format("{:06d}", k) / "mask" /
                                      fmt::format("{}_000000.png", entry.path().stem().string());
          fs::copy_file(truth_mask, masks / (name + ".png"), fs::copy_options::overwrite_existing);
        }
        mesh_args += fmt::format(" {} '{}'", reuse ? "--masks" : "--tool-masks", masks.string());
      }
      const fs::path log = work / "logs" / ((oracle_masks ? "oracle_scan_" : "scan_") + s.tools[k] + ".log");
      const std::string command =
          reuse ? fmt::format("'{}' mesh '{}' {}", ttool_exe, out.string(), mesh_args)
                : fmt::format("'{}' scan '{}' --board '{}' --camera '{}' --out '{}' --no-progress {} {}", ttool_exe,
                              (scene / "images").string(), (scene / "board.yaml").string(), calib.string(),
                              out.string(), mesh_args, s.extra_scan_args);
      const auto start = std::chrono::steady_clock::now();
      const int code = run(command, log);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      // A mesh-stage failure still leaves the cameras to score; a camera failure does not.
      if (code != 0 && !(s.mesh && fs::exists(out / "scan.json"))) {
        throw ttool::Error(fmt::format("`{}` failed; its output is in {}.", command, log.string()));
      }
      rows.push_back(ttool::bench::evaluate_capture(s.tools[k], truth, out, seconds));
      ttool::bench::print_capture_row(rows.back());
      if (s.mesh) {
        if (code == 0) {
          mesh_rows.push_back(ttool::bench::evaluate_mesh(s.tools[k], lib, scan_library, out, scoring, seconds));
        } else {
          ttool::bench::MeshRow failed;
          failed.tool = s.tools[k];
          failed.failure = last_error(log);
          failed.seconds = seconds;
          mesh_rows.push_back(failed);
        }
        ttool::bench::print_mesh_row(mesh_rows.back());
      }
      std::fflush(stdout);
    }
    ttool::bench::print_capture_table(rows, fmt::format("{} photos of {}x{} per tool, {} spp", [&] {
      int n = 0;
      for (int v : s.ring_views) n += v;
      return n;
    }(), s.width, s.height, s.spp));
    if (s.mesh) {
      ttool::bench::print_mesh_table(
          mesh_rows, fmt::format("mesh stage, --stand-height {} --hidden-length {}; IoU over {} views of TTool's "
                                 "camera (calibration_orange_A_1280_720_r.yml)",
                                 s.stand_height_mm, s.stand_insert_mm, scoring.views));
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
