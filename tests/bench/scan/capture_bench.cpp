// Synthetic captures of catalogue tools (rendered with TTool's lens on a 4:3 sensor) through the
// whole `ttool scan`: registered photos, the scale error against the renderer's exact cameras,
// the camera-centre error in the board frame, and the wall time. With --mesh (once the mesh stage
// has landed) also the scanned model against the catalogue model. docs/benchmarks.md records it.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bench_machine.hpp"
#include "capture_eval.hpp"
#include "ttool/core/camera_io.hpp"
#include "ttool/core/colmap_model.hpp"
#include "ttool/core/error.hpp"

namespace fs = std::filesystem;

namespace {

struct Settings {
  std::vector<std::string> tools{"twist_drill_bit_32_165", "self_feeding_bit_40_90", "circular_saw_blade_makita_190"};
  int width = 1600, height = 1200;
  std::vector<int> ring_views{14, 14, 12};
  int spp = 16;
  std::string work = std::string(TTOOL_BINARY_DIR) + "/bench-scan-capture";
  std::string data;
  std::string extra_scan_args;
  bool rerender = false;
};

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
  const int elevations[] = {25, 45, 65};
  for (std::size_t i = 0; i < s.ring_views.size(); ++i) {
    rings += fmt::format("    - {{elevation_deg: {}, views: {}}}\n", elevations[i], s.ring_views[i]);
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
  stand_height_mm: 30
  stand_insert_mm: 25
)",
                     fmt::arg("count", count * static_cast<int>(s.tools.size())), fmt::arg("tools", tools),
                     fmt::arg("data", s.data), fmt::arg("w", s.width), fmt::arg("h", s.height),
                     fmt::arg("spp", s.spp), fmt::arg("board", board_yaml), fmt::arg("rings", rings));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Synthetic captures through `ttool scan`: registration, scale error, centre error, time"};
  Settings s;
  bool quick = false;
  std::string ttool_exe = TTOOL_EXE;
  app.add_flag("--quick", quick, "24 photos of 640x480 at 8 spp (a smoke run); default 40 of 1600x1200");
  app.add_option("--tools", s.tools, "Catalogue tool ids, one capture each")->delimiter(',')->capture_default_str();
  app.add_option("--spp", s.spp, "Samples per pixel of the renders")->capture_default_str();
  app.add_option("--work", s.work, "Scratch folder (renders are reused when their recipe is unchanged)")
      ->capture_default_str();
  app.add_option("--data", s.data, "shared/data folder (default: $TTOOL_REAL_DATA, else ../shared/data)");
  app.add_option("--scan-args", s.extra_scan_args, "Extra arguments for every `ttool scan`");
  app.add_option("--ttool", ttool_exe, "The ttool executable")->capture_default_str();
  app.add_flag("--rerender", s.rerender, "Render again even when the renders exist");
  CLI11_PARSE(app, argc, argv);
  if (quick) {
    s.width = 640;
    s.height = 480;
    s.ring_views = {8, 8, 8};
    s.spp = std::min(s.spp, 8);
    s.work += "-quick";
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
    for (const auto& id : s.tools) {
      if (fs::exists(lib / id / "tool.json")) continue;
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
    for (std::size_t k = 0; k < s.tools.size(); ++k) {
      const fs::path scene = renders / "capture" / fmt::format("{:06d}", k);
      const ttool::SparseModel truth = ttool::read_sparse_model(scene / "sparse_gt");
      // The user's calibration file: the exact lens, as a careful OpenCV calibration would give.
      const fs::path calib = work / fmt::format("camera_{:06d}.yml", k);
      ttool::write_opencv_camera_yaml(truth.cameras.begin()->second, calib);
      const fs::path out = work / ("scan_" + s.tools[k]);
      fs::remove_all(out);
      const auto start = std::chrono::steady_clock::now();
      run_or_throw(fmt::format("'{}' scan '{}' --board '{}' --camera '{}' --out '{}' --no-progress {}", ttool_exe,
                               (scene / "images").string(), (scene / "board.yaml").string(), calib.string(),
                               out.string(), s.extra_scan_args),
                   work / "logs" / ("scan_" + s.tools[k] + ".log"));
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      rows.push_back(ttool::bench::evaluate_capture(s.tools[k], truth, out, seconds));
      ttool::bench::print_capture_row(rows.back());
      std::fflush(stdout);
    }
    ttool::bench::print_capture_table(rows, fmt::format("{} photos of {}x{} per tool, {} spp", [&] {
      int n = 0;
      for (int v : s.ring_views) n += v;
      return n;
    }(), s.width, s.height, s.spp));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
