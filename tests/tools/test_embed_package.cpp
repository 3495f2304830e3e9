// The embeddable CMake package: install ttool into a fresh prefix, build examples/embed_tracker
// against it with find_package(ttool), and track a rendered frame with the example. It installs,
// configures and compiles, so it takes a minute or two: filter it out with
// --gtest_filter=-EmbedPackage.* (or ctest -E EmbedPackage) for a quick run.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "run_command.hpp"
#include "test_data.hpp"
#include "ttool/core/pose_formats.hpp"

namespace {

namespace fs = std::filesystem;
using ttool::test::run_command;

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// One frame of a tracking sequence through TTool's camera A (inline, so no real data is needed),
// procedural workshop light, one sample per pixel.
void write_recipe(const fs::path& path) {
  std::ofstream(path) << R"(format_version: 1
kind: sequence
name: embed
seed: 3
count: 1
tools: [spade_drill_bit_25_150]
camera:
  inline: {model: radtan, width: 1280, height: 720, fx: 561.79718862595769, fy: 561.46049053435411, cx: 643.49424059711373, cy: 344.30617832682464, distortion: [-0.24776321654659408, 0.074589742789025762, 0.00020010415733276928, 0.00023476155179987635, -0.010510058960990047]}
output: {format: png}
render: {samples_per_pixel: 1, max_bounces: 3}
split: {validation_fraction: 0}
writers: {bop: true, classify: false, coco: false}
sequence: {frames: 30}
)";
}

// The same camera for the tracker, as an OpenCV FileStorage YAML file.
void write_camera(const fs::path& path) {
  std::ofstream(path) << "%YAML:1.0\n---\nimage_width: 1280\nimage_height: 720\n"
                         "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                         "   data: [ 561.79718862595769, 0., 643.49424059711373, 0., 561.46049053435411, 344.30617832682464, 0., 0., 1. ]\n"
                         "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
                         "   data: [ -0.24776321654659408, 0.074589742789025762, 0.00020010415733276928, 0.00023476155179987635, "
                         "-0.010510058960990047 ]\n";
}

TEST(EmbedPackage, InstallsAndAnExampleBuiltWithFindPackageTracksAFrame) {
  const fs::path dir = ttool::test::scratch_dir("embed_package");
  const fs::path prefix = dir / "prefix";
  auto r = run_command("cmake --install " + q(TTOOL_BINARY_DIR) + " --prefix " + q(prefix) + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(fs::exists(prefix / "lib/cmake/ttool/ttoolConfig.cmake"));
  ASSERT_TRUE(fs::exists(prefix / "include/ttool/track/tracker.hpp"));
  ASSERT_TRUE(fs::exists(prefix / "include/ttool/version.hpp"));

  const fs::path build = dir / "build";
  r = run_command("cmake -S " + q(fs::path(TTOOL_SOURCE_DIR) / "examples/embed_tracker") + " -B " + q(build) +
                  " -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=" + q(prefix) + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_command("cmake --build " + q(build) + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;

  // The installed ttool makes the inputs: a library tool with its tracker model, and a frame.
  const fs::path ttool = prefix / "bin/ttool";
  const fs::path library = dir / "lib";
  r = run_command(q(ttool) + " library add-parametric spade_drill_bit_25_150 --toolset " +
                  q(fs::path(TTOOL_SOURCE_DIR) / "recipes/toolsets/ttool-paper.yaml") + " --tracker-image-size 300 --library " +
                  q(library) + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  write_recipe(dir / "recipe.yaml");
  r = run_command(q(ttool) + " render --recipe " + q(dir / "recipe.yaml") + " --library " + q(library) + " --out " +
                  q(dir / "frames") + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream record_file(dir / "frames/records/000000/000000.json");
  const nlohmann::json record = nlohmann::json::parse(record_file);
  const ttool::Pose truth = ttool::pose_from_bop_json(record.at("scene_gt").at(0), "record");

  // The user's rough pose: 3 mm off across the view.
  ttool::Pose rough = truth;
  rough.translation() += Eigen::Vector3d(3.0, 0.0, 0.0);
  std::ofstream(dir / "init.json") << ttool::to_bop_json(rough).dump();
  write_camera(dir / "camera.yml");
  const fs::path frame = dir / "frames" / record.at("rgb_file").get<std::string>();
  r = run_command(q(build / "embed_tracker") + " " + q(library) + " spade_drill_bit_25_150 " + q(dir / "camera.yml") + " " +
                  q(dir / "init.json") + " " + q(frame) + " " + q(frame) + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;

  // Two lines, one per frame; after the second the tip (z = 150 mm) is back near the truth.
  std::istringstream lines(r.output);
  std::string line, last;
  int count = 0;
  while (std::getline(lines, line)) {
    if (line.rfind("{", 0) == 0) {
      last = line;
      ++count;
    }
  }
  ASSERT_EQ(count, 2) << r.output;
  const nlohmann::json result = nlohmann::json::parse(last);
  EXPECT_EQ(result.at("status"), "TRACK") << last;
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) m(i / 4, i % 4) = result.at("T_cm").at(static_cast<std::size_t>(i)).get<double>();
  const ttool::Pose estimate(m);
  const Eigen::Vector3d tip(0.0, 0.0, 150.0);
  const double tip_error = (estimate * tip - truth * tip).norm();
  const double start_error = (rough * tip - truth * tip).norm();
  std::printf("[ metrics  ] embedded tracker: tip error %.2f mm after two frames (3.00 mm at the start)\n", tip_error);
  EXPECT_NEAR(start_error, 3.0, 1e-9);
  EXPECT_LT(tip_error, 1.5);
}

}  // namespace
