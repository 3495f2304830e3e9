// The one-command scan on a rendered capture with clutter on the table: the photos, the printed
// board and the calibration are all a user has (the renderer's masks and cameras are not used).
// `ttool mesh` is killed while it wraps, which must leave the library as it was; run again, it
// puts a model of the tool alone, with the clutter dropped, into the library.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "run_command.hpp"
#include "test_data.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/camera_io.hpp"
#include "ttool/core/colmap_model.hpp"
#include "ttool/core/library.hpp"

namespace {

namespace fs = std::filesystem;
using ttool::test::run_command;

const std::string kTool = "twist_drill_bit_32_165";

std::string quote(const fs::path& p) { return "'" + p.string() + "'"; }
std::string ttool_cmd(const std::string& args) { return std::string(TTOOL_EXE) + " " + args + " 2>&1"; }

// Every file under `root` (relative path → bytes), the lock file aside.
std::map<std::string, std::string> tree(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    const std::string rel = fs::relative(entry.path(), root).string();
    if (rel == ".lock") continue;
    files[rel] = entry.is_regular_file() ? ttool::read_file(entry.path()) : std::string("<dir>");
  }
  return files;
}

// TTool's orange camera cropped to 4:3 and shrunk to 640 x 480 (about 1.1 mm a pixel at the
// tool), 24 photos on three rings, five objects on and round the page.
std::string capture_recipe(const fs::path& board_yaml) {
  return fmt::format(R"(kind: capture
seed: 5
count: 24
tools: [{tool}]
camera:
  inline: {{model: radtan, width: 1280, height: 720, fx: 561.797, fy: 561.460, cx: 643.494, cy: 344.306,
           distortion: [-0.247763, 0.0745897, 0.000200104, 0.000234762, -0.0105101]}}
output: {{crop: [160, 0, 960, 720], size: [640, 480], format: jpg, jpeg_quality: 92}}
render: {{samples_per_pixel: 4, max_bounces: 4}}
tool_finish: {{bare_steel: 1, black_oxide: 0, chrome: 0, painted: 0}}
writers: {{bop: true, classify: false, coco: false}}
capture:
  board: {board}
  rings: [{{elevation_deg: 25, views: 8}}, {{elevation_deg: 45, views: 8}}, {{elevation_deg: 65, views: 8}}]
  distance_mm: [380, 460]
  stand_height_mm: 30
  stand_insert_mm: 25
  clutter_objects: 5
)",
                     fmt::arg("tool", kTool), fmt::arg("board", board_yaml.string()));
}

}  // namespace

TEST(ScanClutterCli, KilledMeshStageLeavesTheLibraryAndTheRerunDropsTheClutter) {
  const fs::path dir = ttool::test::scratch_dir("scan_clutter");
  const fs::path toolset = ttool::test::source_dir() / "recipes" / "toolsets" / "ttool-paper.yaml";
  // The catalogue model is what was photographed (and what the scan is scored against).
  const fs::path truth = dir / "truth";
  auto r = run_command(ttool_cmd(fmt::format("library add-parametric {} --toolset {} --library {} --no-tracker-model", kTool,
                                             quote(toolset), quote(truth))));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_command(ttool_cmd("board --layout charuco --rows 7 --cols 5 --square 36 --marker 27 --out " + quote(dir / "board")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ttool::write_file_atomic(dir / "capture.yaml", capture_recipe(dir / "board" / "board.yaml"));
  r = run_command(ttool_cmd(fmt::format("render --recipe {} --library {} --out {}", quote(dir / "capture.yaml"), quote(truth),
                                        quote(dir / "render"))));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path scene = dir / "render" / "capture" / "000000";
  // The user's calibration: the lens, not the poses.
  const fs::path calib = dir / "camera.yml";
  ttool::write_opencv_camera_yaml(ttool::read_sparse_model(scene / "sparse_gt").cameras.begin()->second, calib);

  const fs::path work = dir / "scan";
  r = run_command(ttool_cmd(fmt::format("scan {} --board {} --camera {} --out {} --no-progress", quote(scene / "images"),
                                        quote(scene / "board.yaml"), quote(calib), quote(work))));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // With the board and the calibration, the board places the cameras and plans the pairs. At
  // 640x480 with clutter on the page some photos keep fewer than 8 board corners (17 of 24 placed,
  // measured); the others are matched with every photo.
  const auto scan_json = nlohmann::json::parse(ttool::read_file(work / "scan.json"));
  EXPECT_EQ(scan_json["colmap"]["matcher"], "board");
  EXPECT_GE(scan_json["colmap"]["photos_placed_by_board"].get<int>(), 12) << "at least half, or it falls back";
  EXPECT_LT(scan_json["colmap"]["pairs_matched"].get<int>(), 24 * 23 / 2) << "fewer pairs than an exhaustive match";
  EXPECT_EQ(scan_json["images"]["registered"], 24);

  // A library that already holds a tool, as a user's would.
  const fs::path library = dir / "library";
  r = run_command(ttool_cmd(fmt::format("library add-parametric spade_drill_bit_25_150 --toolset {} --library {} --no-tracker-model",
                                        quote(toolset), quote(library))));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto before = tree(library);
  const std::string mesh_args = fmt::format("mesh {} --tool {} --library {} --stand-height 30 --hidden-length 25 --no-tracker-model",
                                            quote(work), kTool, quote(library));

  // Killed while it wraps: silhouettes and carving are done, the library is not yet written.
  const fs::path log = dir / "killed_mesh.log";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string line = "exec " + std::string(TTOOL_EXE) + " " + mesh_args + " > " + quote(log) + " 2>&1";
    execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  bool wrapping = false;
  while (!wrapping && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    wrapping = fs::exists(log) && ttool::read_file(log).find("wrapping") != std::string::npos;
    int status = 0;
    if (!wrapping && waitpid(child, &status, WNOHANG) == child) FAIL() << "ttool mesh ended before it wrapped:\n" << ttool::read_file(log);
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(wrapping) << ttool::read_file(log);
  ASSERT_TRUE(WIFSIGNALED(status)) << "ttool mesh finished before it could be killed:\n" << ttool::read_file(log);
  const auto after_kill = tree(library);
  EXPECT_EQ(after_kill.size(), before.size());
  for (const auto& [name, bytes] : after_kill) {
    const auto it = before.find(name);
    EXPECT_TRUE(it != before.end() && it->second == bytes) << name << " was added or changed by the killed run";
  }
  EXPECT_EQ(ttool::ToolLibrary::open(library).ids(), std::vector<std::string>{"spade_drill_bit_25_150"});

  // Run again to the end.
  r = run_command(ttool_cmd(mesh_args));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto summary = nlohmann::json::parse(ttool::read_file(work / "mesh.json"));
  const auto nominal = ttool::ToolLibrary::open(truth).get(kTool).nominal_dimensions_mm;
  const double length_error = summary["length_mm"].get<double>() - nominal.at("length");
  const double diameter_error = summary["diameter_mm"].get<double>() - nominal.at("diameter");
  std::printf("[ clutter  ] scanned %s: length %.2f mm (error %+.2f), diameter %.2f mm (error %+.2f), %.0f s\n", kTool.c_str(),
              summary["length_mm"].get<double>(), length_error, summary["diameter_mm"].get<double>(), diameter_error,
              summary["seconds"]["total"].get<double>());
  // The quick bench without clutter measured -3.7 mm / +2.9 mm on this tool at this resolution
  // (docs/benchmarks.md); clutter kept in the model would widen it by 15 mm or more.
  EXPECT_LT(std::abs(length_error), 6.0);
  EXPECT_LT(std::abs(diameter_error), 5.0);
  r = run_command(ttool_cmd("library validate --library " + quote(library)));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(ttool::ToolLibrary::open(library).ids().size(), 2u);
  EXPECT_EQ(ttool::ToolLibrary::open(library).get(kTool).typology, "twist_drill_bit");
  // The spade bit is untouched.
  const auto final_tree = tree(library);
  for (const auto& [name, bytes] : before) {
    if (name.rfind("spade_drill_bit_25_150", 0) != 0) continue;
    const auto it = final_tree.find(name);
    EXPECT_TRUE(it != final_tree.end() && it->second == bytes) << name;
  }
}
