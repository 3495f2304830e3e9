// `ttool library prepare-tracker` and `ttool track` end to end: a catalogue tool, its tracker
// model, a folder of frames, and every output file; plus the errors a user meets first.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "run_command.hpp"
#include "test_data.hpp"

namespace {

namespace fs = std::filesystem;
using ttool::test::run_command;

std::string ttool_cmd(const std::string& args) { return std::string(TTOOL_EXE) + " " + args; }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// The TTool camera's values as an OpenCV FileStorage YAML file.
void write_camera(const fs::path& path) {
  std::ofstream(path) << "%YAML:1.0\n---\nimage_width: 1280\nimage_height: 720\n"
                         "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                         "   data: [ 561.797, 0., 643.494, 0., 561.460, 344.306, 0., 0., 1. ]\n"
                         "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
                         "   data: [ -0.247763, 0.0745897, 0.000200104, 0.000234762, -0.0105101 ]\n";
}

// A binary PPM: grey workshop wall with a brighter bar where the bit roughly is.
void write_frame(const fs::path& path, int shift) {
  std::ofstream out(path, std::ios::binary);
  out << "P6\n1280 720\n255\n";
  for (int y = 0; y < 720; ++y) {
    for (int x = 0; x < 1280; ++x) {
      const bool bar = std::abs(x - 640 - shift) < 30 && y > 250;
      const unsigned char rgb[3] = {static_cast<unsigned char>(bar ? 210 : 70), static_cast<unsigned char>(bar ? 200 : 90),
                                    static_cast<unsigned char>(bar ? 180 : 60 + (x / 40) % 20)};
      out.write(reinterpret_cast<const char*>(rgb), 3);
    }
  }
}

class TrackCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // ctest runs each test in its own process, in parallel: one library per process.
    dir_ = new fs::path(ttool::test::scratch_dir("track_cli." + std::to_string(::getpid())));
    const std::string recipe = (ttool::test::source_dir() / "recipes/toolsets/ttool-paper.yaml").string();
    const auto r = run_command(ttool_cmd("library add-parametric twist_drill_bit_32_165 --toolset " + recipe +
                                         " --triangles 8000 --no-tracker-model --library " + lib()));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static std::string lib() { return (*dir_ / "library").string(); }
  static fs::path* dir_;
};
fs::path* TrackCli::dir_ = nullptr;

TEST_F(TrackCli, PrepareTrackerWritesADeterministicModelAndTrackWritesEveryOutput) {
  const std::string prepare = "library prepare-tracker twist_drill_bit_32_165 --subdivisions 2 --points 100 --image-size 300 --library " + lib();
  auto r = run_command(ttool_cmd(prepare));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path model = *dir_ / "library" / "twist_drill_bit_32_165" / "tracker_model.bin";
  ASSERT_TRUE(fs::exists(model));
  // 140-byte header, 162 views of 16 bytes plus 100 points of 48 bytes (docs/formats/tracker-model.md).
  EXPECT_EQ(fs::file_size(model), 140u + 162u * (16u + 100u * 48u));
  const std::string first = slurp(model);
  r = run_command(ttool_cmd(prepare));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(slurp(model) == first) << "a second prepare-tracker changed the file";
  // The library still validates with the extra file beside the model.
  r = run_command(ttool_cmd("library validate --library " + lib()));
  EXPECT_EQ(r.exit_code, 0) << r.output;

  const fs::path frames = *dir_ / "frames";
  fs::create_directories(frames);
  for (int i = 0; i < 3; ++i) write_frame(frames / ("frame_" + std::to_string(i) + ".ppm"), 2 * i);
  write_camera(*dir_ / "camera.yml");
  // The bit pointing away from the camera, 60 mm below the axis: BOP JSON in mm.
  std::ofstream(*dir_ / "init.json") << R"({"cam_R_m2c": [1, 0, 0, 0, 0, -1, 0, 1, 0], "cam_t_m2c": [0, 60, 80]})";
  const fs::path out = *dir_ / "poses.jsonl", overlay = *dir_ / "overlay.mp4", exported = *dir_ / "ttool_poses.txt";
  r = run_command(ttool_cmd("track --library " + lib() + " --tool twist_drill_bit_32_165 --camera " + (*dir_ / "camera.yml").string() +
                            " --input " + frames.string() + " --init " + (*dir_ / "init.json").string() + " --out " + out.string() +
                            " --overlay " + overlay.string() + " --export-ttool " + exported.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;

  std::istringstream lines(slurp(out));
  std::string line;
  int count = 0;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_EQ(j.at("frame").get<int>(), count);
    const std::string status = j.at("status");
    EXPECT_TRUE(status == "TRACK" || status == "FREEZE" || status == "RESET") << status;
    const double score = j.at("score");
    EXPECT_TRUE(score >= 0.0 && score <= 1.0) << score;
    ASSERT_EQ(j.at("T_cm").size(), 16u);
    for (const auto& v : j.at("T_cm")) EXPECT_TRUE(std::isfinite(v.get<double>()));
    EXPECT_DOUBLE_EQ(j.at("T_cm")[15].get<double>(), 1.0);
    ++count;
  }
  EXPECT_EQ(count, 3);
  EXPECT_GT(fs::file_size(overlay), 1000u);
  const std::string ttool_text = slurp(exported);
  std::size_t poses = 0;
  for (auto p = ttool_text.find("pose:"); p != std::string::npos; p = ttool_text.find("pose:", p + 1)) ++poses;
  EXPECT_EQ(poses, 3u);

  // The same start as TTool 4x4 text in metres gives the same first frame.
  std::ofstream(*dir_ / "init.txt") << "pose:\n1 0 0 0\n0 0 -1 0.06\n0 1 0 0.08\n0 0 0 1\n";
  const fs::path out2 = *dir_ / "poses2.jsonl";
  r = run_command(ttool_cmd("track --library " + lib() + " --tool twist_drill_bit_32_165 --camera " + (*dir_ / "camera.yml").string() +
                            " --input " + frames.string() + " --init " + (*dir_ / "init.txt").string() + " --out " + out2.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(slurp(out2), slurp(out)) << "same input, same poses.jsonl";
}

TEST_F(TrackCli, AdvisesViewsAtTheCamerasDistanceAndIsQuietOnceTheyAreThere) {
  const std::string prepare = "library prepare-tracker twist_drill_bit_32_165 --subdivisions 2 --points 100 --image-size 300 --library " + lib();
  auto r = run_command(ttool_cmd(prepare));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path frames = *dir_ / "frames_distance";
  fs::create_directories(frames);
  write_frame(frames / "frame_0.ppm", 0);
  write_camera(*dir_ / "camera_distance.yml");
  // The model's centre (z = 82.5 mm) 83 mm from the camera; the default views are 250 mm away.
  std::ofstream(*dir_ / "init_distance.json") << R"({"cam_R_m2c": [1, 0, 0, 0, 0, -1, 0, 1, 0], "cam_t_m2c": [0, 60, 80]})";
  const std::string track = "track --library " + lib() + " --tool twist_drill_bit_32_165 --camera " +
                            (*dir_ / "camera_distance.yml").string() + " --input " + frames.string() + " --init " +
                            (*dir_ / "init_distance.json").string() + " --out " + (*dir_ / "distance.jsonl").string();
  r = run_command(ttool_cmd(track));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto advice = r.output.find("--sphere-radius ");
  ASSERT_NE(advice, std::string::npos) << "no advice on the view distance:\n" << r.output;
  EXPECT_NE(r.output.find("camera 83 mm from it"), std::string::npos) << r.output;
  // Never nearer than 10 % outside the bounding sphere (a radius of about 84 mm here): 92-93 mm.
  const int radius = std::stoi(r.output.substr(advice + 16));
  EXPECT_GE(radius, 91);
  EXPECT_LE(radius, 93);
  r = run_command(ttool_cmd(prepare + " --sphere-radius " + std::to_string(radius)));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_command(ttool_cmd(track));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("--sphere-radius"), std::string::npos) << r.output;
}

TEST_F(TrackCli, WrongToolCameraOrMissingModelGiveOneClearSentence) {
  write_camera(*dir_ / "camera_ok.yml");
  std::ofstream(*dir_ / "init_ok.json") << R"({"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 200]})";
  const fs::path frames = *dir_ / "frames_err";
  fs::create_directories(frames);
  write_frame(frames / "a.ppm", 0);
  const std::string common = " --input " + frames.string() + " --init " + (*dir_ / "init_ok.json").string();

  auto r = run_command(ttool_cmd("track --library " + lib() + " --tool no_such_bit --camera " + (*dir_ / "camera_ok.yml").string() + common));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("no_such_bit"), std::string::npos) << r.output;

  r = run_command(ttool_cmd("track --library " + lib() + " --tool twist_drill_bit_32_165 --camera " + (*dir_ / "missing.yml").string() + common));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("missing.yml"), std::string::npos) << r.output;

  std::ofstream(*dir_ / "broken.yml") << "%YAML:1.0\n---\nimage_width: 1280\n";
  r = run_command(ttool_cmd("track --library " + lib() + " --tool twist_drill_bit_32_165 --camera " + (*dir_ / "broken.yml").string() + common));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("broken.yml"), std::string::npos) << r.output;

  // A vibration of zero or less would make the shake prior infinitely stiff.
  r = run_command(ttool_cmd("track --library " + lib() + " --tool twist_drill_bit_32_165 --camera " + (*dir_ / "camera_ok.yml").string() + common +
                            " --shake-deg 0"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("--shake-deg"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--hand-held"), std::string::npos) << r.output;

  // A tool without a tracker model says how to make one.
  const std::string recipe = (ttool::test::source_dir() / "recipes/toolsets/ttool-paper.yaml").string();
  r = run_command(ttool_cmd("library add-parametric spade_drill_bit_25_150 --toolset " + recipe + " --triangles 4000 --no-tracker-model --library " + lib()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_command(ttool_cmd("track --library " + lib() + " --tool spade_drill_bit_25_150 --camera " + (*dir_ / "camera_ok.yml").string() + common));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("prepare-tracker"), std::string::npos) << r.output;
}

TEST_F(TrackCli, AddParametricBuildsTheTrackerModelUnlessToldNot) {
  const std::string recipe = (ttool::test::source_dir() / "recipes/toolsets/ttool-paper.yaml").string();
  const auto r = run_command(ttool_cmd("library add-parametric brad_point_drill_bit_20_150 --toolset " + recipe +
                                       " --triangles 4000 --tracker-image-size 300 --library " + lib()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("tracker model of brad_point_drill_bit_20_150: 2562 views x 200 points at 300 px"), std::string::npos)
      << r.output;
  // docs/formats/tracker-model.md: a 140-byte header, then per view 16 bytes and 48 per point.
  const fs::path model = *dir_ / "library" / "brad_point_drill_bit_20_150" / "tracker_model.bin";
  ASSERT_TRUE(fs::exists(model));
  EXPECT_EQ(fs::file_size(model), 140u + 2562u * (16u + 200u * 48u));
  // `ttool track` runs on it as it is.
  write_camera(*dir_ / "camera_auto.yml");
  std::ofstream(*dir_ / "init_auto.json") << R"({"cam_R_m2c": [1, 0, 0, 0, 0, -1, 0, 1, 0], "cam_t_m2c": [0, 60, 80]})";
  const fs::path frames = *dir_ / "frames_auto";
  fs::create_directories(frames);
  write_frame(frames / "a.ppm", 0);
  const auto t = run_command(ttool_cmd("track --library " + lib() + " --tool brad_point_drill_bit_20_150 --camera " +
                                       (*dir_ / "camera_auto.yml").string() + " --input " + frames.string() + " --init " +
                                       (*dir_ / "init_auto.json").string() + " --out " + (*dir_ / "auto.jsonl").string()));
  EXPECT_EQ(t.exit_code, 0) << t.output;
  EXPECT_NE(slurp(*dir_ / "auto.jsonl").find("\"frame\":0"), std::string::npos);
}

}  // namespace
