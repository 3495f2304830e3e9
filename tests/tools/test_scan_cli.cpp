// `ttool scan` run the way a user runs it: real photos, and every kind of bad input.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "run_command.hpp"
#include "test_data.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/colmap_model.hpp"

namespace {

namespace fs = std::filesystem;
using ttool::test::run_command;

std::string ttool_cmd(const std::string& args) { return std::string(TTOOL_EXE) + " " + args; }

// The last line of the output: a failing command ends with its one-sentence error.
std::string last_line(const std::string& output) {
  std::string s = output;
  while (!s.empty() && s.back() == '\n') s.pop_back();
  const auto nl = s.rfind('\n');
  return nl == std::string::npos ? s : s.substr(nl + 1);
}

fs::path copy_photos(const fs::path& from, const std::vector<std::string>& names, const fs::path& to) {
  fs::create_directories(to);
  for (const auto& n : names) fs::copy_file(from / n, to / n);
  return to;
}

std::vector<std::string> kermit_names(int count) {
  std::vector<std::string> names;
  for (int i = 0; i < count; ++i) names.push_back(fmt::format("kermit{:03d}.jpg", i));
  return names;
}

void expect_nothing_written(const fs::path& work) {
  EXPECT_FALSE(fs::exists(work / "sparse")) << work;
  EXPECT_FALSE(fs::exists(work / "scan.json")) << work;
}

TEST(ScanCli, KermitRegistersAllElevenSkipsTheCorruptPhotoAndWarnsThereIsNoScale) {
  TTOOL_REAL_DATA_OR_SKIP(data);
  const auto scratch = ttool::test::scratch_dir("scan_cli_kermit");
  const auto photos = copy_photos(data / "sfm" / "kermit", kermit_names(11), scratch / "photos");
  const std::string jpeg = ttool::read_file(photos / "kermit000.jpg");
  ttool::write_file_atomic(photos / "kermit011_cut.jpg", jpeg.substr(0, jpeg.size() / 3));
  const auto work = scratch / "work";
  const auto start = std::chrono::steady_clock::now();
  const auto r = run_command(ttool_cmd("scan " + photos.string() + " --out " + work.string() +
                                       " --max-features 1024 --no-progress"));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("NO SCALE"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("kermit011_cut.jpg skipped"), std::string::npos) << r.output;

  const auto report = nlohmann::json::parse(ttool::read_file(work / "scan.json"));
  EXPECT_EQ(report["images"]["found"], 12);
  EXPECT_EQ(report["images"]["usable"], 11);
  EXPECT_EQ(report["images"]["registered"], 11);
  ASSERT_EQ(report["rejected"].size(), 1u);
  EXPECT_EQ(report["rejected"][0]["image"], "kermit011_cut.jpg");
  EXPECT_EQ(report["metric"], false);
  EXPECT_TRUE(report["scale"].is_null());
  const ttool::SparseModel model = ttool::read_sparse_model(work / "sparse");
  EXPECT_EQ(model.images.size(), 11u);
  EXPECT_TRUE(fs::exists(work / "colmap" / "logs" / "mapper.log"));
  std::printf("[ measured ] ttool scan on kermit (11 photos + 1 corrupt, 1024 features): %.1f s\n", seconds);
}

TEST(ScanCli, BoardThatThePhotosDoNotShowFailsBeforeColmapAndWritesNothing) {
  TTOOL_REAL_DATA_OR_SKIP(data);
  const auto scratch = ttool::test::scratch_dir("scan_cli_no_markers");
  ASSERT_EQ(run_command(ttool_cmd("board --rows 7 --cols 5 --square 30 --marker 22 --dpi 50 --out " +
                                  (scratch / "board").string()))
                .exit_code,
            0);
  const auto work = scratch / "work";
  const auto r = run_command(ttool_cmd("scan " + (data / "sfm" / "kermit").string() + " --board " +
                                       (scratch / "board" / "board.yaml").string() + " --out " + work.string()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(last_line(r.output).rfind("error: no marker of the board", 0), 0u) << r.output;
  EXPECT_NE(r.output.find("board.yaml"), std::string::npos) << r.output;
  expect_nothing_written(work);
  EXPECT_FALSE(fs::exists(work / "colmap")) << "COLMAP must not have run";
}

TEST(ScanCli, BoardYamlThatDoesNotMatchThePrintIsRefused) {
  TTOOL_REAL_DATA_OR_SKIP(data);
  const auto scratch = ttool::test::scratch_dir("scan_cli_wrong_board");
  const auto photos = copy_photos(data / "markers" / "charuco", {"choriginal.jpg", "chocclusion_original.jpg"},
                                  scratch / "photos");
  // The print is 5 x 7 squares of 40 mm with 20 mm DICT_6X6_250 markers.
  struct Case {
    std::string board_args, expected;
  };
  int index = 0;
  for (const Case& c : {Case{"--rows 7 --cols 5 --square 40 --marker 20 --dict DICT_4X4_50", "family"},
                        Case{"--rows 7 --cols 5 --square 40 --marker 30", "do not sit where"},
                        Case{"--rows 3 --cols 3 --square 40 --marker 20", "ids the board does not hold"}}) {
    const auto board = scratch / ("board" + std::to_string(index++));
    ASSERT_EQ(run_command(ttool_cmd("board " + c.board_args + " --dpi 50 --out " + board.string())).exit_code, 0);
    const auto work = scratch / "work";
    const auto r = run_command(ttool_cmd("scan " + photos.string() + " --board " + (board / "board.yaml").string() +
                                         " --out " + work.string()));
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(last_line(r.output).find(c.expected), std::string::npos) << c.board_args << "\n" << r.output;
    expect_nothing_written(work);
  }
  // The right board: found, but two photos are too few for structure from motion.
  ASSERT_EQ(run_command(ttool_cmd("board --rows 7 --cols 5 --square 40 --marker 20 --dpi 50 --out " +
                                  (scratch / "right").string()))
                .exit_code,
            0);
  const auto r = run_command(ttool_cmd("scan " + photos.string() + " --board " + (scratch / "right" / "board.yaml").string() +
                                       " --out " + (scratch / "work").string()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(last_line(r.output).find("only 2 of the 2 images"), std::string::npos) << r.output;
}

TEST(ScanCli, BoardMatcherWithoutACalibrationIsRefusedBeforeAnyWork) {
  const auto scratch = ttool::test::scratch_dir("scan_cli_board_matcher");
  fs::create_directories(scratch / "photos");
  const auto work = scratch / "work";
  const auto r = run_command(ttool_cmd("scan " + (scratch / "photos").string() + " --board board.yaml --matcher board --out " +
                                       work.string()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(last_line(r.output), "error: --matcher board places the cameras from the board through the calibration, so "
                                 "it needs --board and --camera; use --matcher auto or exhaustive.")
      << r.output;
  expect_nothing_written(work);
}

TEST(ScanCli, TwoPhotosAreTooFew) {
  TTOOL_REAL_DATA_OR_SKIP(data);
  const auto scratch = ttool::test::scratch_dir("scan_cli_two");
  const auto photos = copy_photos(data / "sfm" / "kermit", kermit_names(2), scratch / "photos");
  const auto r = run_command(ttool_cmd("scan " + photos.string() + " --out " + (scratch / "work").string()));
  EXPECT_EQ(r.exit_code, 1);
  const std::string error = last_line(r.output);
  EXPECT_EQ(error.rfind("error: only 2 of the 2 images", 0), 0u) << r.output;
  EXPECT_NE(error.find("at least 3"), std::string::npos) << r.output;
  expect_nothing_written(scratch / "work");
}

TEST(ScanCli, MissingColmapSaysHowToInstallIt) {
  TTOOL_REAL_DATA_OR_SKIP(data);
  const auto scratch = ttool::test::scratch_dir("scan_cli_no_colmap");
  const auto r = run_command(ttool_cmd("scan " + (data / "sfm" / "kermit").string() + " --colmap /nonexistent/colmap --out " +
                                       (scratch / "work").string()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(last_line(r.output).find("sudo apt install colmap"), std::string::npos) << r.output;
  expect_nothing_written(scratch / "work");
}

TEST(ScanCli, NeverWritesIntoAToolLibrary) {
  TTOOL_REAL_DATA_OR_SKIP(data);
  const auto scratch = ttool::test::scratch_dir("scan_cli_library");
  ttool::write_file_atomic(scratch / "lib" / "library.json", "{}\n");
  const auto r = run_command(ttool_cmd("scan " + (data / "sfm" / "kermit").string() + " --out " +
                                       (scratch / "lib" / "scans" / "x").string()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(last_line(r.output).find("inside the tool library"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(scratch / "lib" / "scans"));
}

}  // namespace
