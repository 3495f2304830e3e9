// `ttool board` run the way a user runs it.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "run_command.hpp"
#include "test_data.hpp"
#include "ttool/core/atomic_file.hpp"

namespace {

using ttool::test::run_command;

std::string ttool_cmd(const std::string& args) { return std::string(TTOOL_EXE) + " " + args; }

TEST(BoardCli, WritesTheFourFilesAtTheRequestedSize) {
  const auto dir = ttool::test::scratch_dir("board_cli") / "board";
  const auto r = run_command(ttool_cmd("board --layout charuco --rows 7 --cols 5 --square 30 --marker 22 --dpi 100 --out " +
                                       dir.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* name : {"board.yaml", "board.png", "board.svg", "board.pdf"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / name)) << name << "\n" << r.output;
  }
  const std::string svg = ttool::read_file(dir / "board.svg");
  EXPECT_NE(svg.find(R"(width="170mm" height="230mm" viewBox="0 0 170 230")"), std::string::npos);  // 150 + 2 x 10
  const std::string yaml = ttool::read_file(dir / "board.yaml");
  EXPECT_NE(yaml.find("layout: charuco\n"), std::string::npos);
  EXPECT_NE(yaml.find("dictionary: DICT_6X6_250\n"), std::string::npos);
  EXPECT_NE(r.output.find("--measured-square"), std::string::npos) << "tells the user how to correct the print";
}

TEST(BoardCli, MeasuredSquareScalesBoardYamlOnly) {
  const auto dir = ttool::test::scratch_dir("board_cli_measured");
  const std::string common = "board --layout apriltag-grid --rows 2 --cols 3 --square 40 --marker 30 --dpi 100 --out ";
  ASSERT_EQ(run_command(ttool_cmd(common + (dir / "nominal").string())).exit_code, 0);
  const auto r = run_command(ttool_cmd(common + (dir / "measured").string() + " --measured-square 39.6"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string yaml = ttool::read_file(dir / "measured" / "board.yaml");
  EXPECT_NE(yaml.find("measured_square_mm: 39.6\n"), std::string::npos);
  EXPECT_NE(yaml.find("scale_correction: 0.99\n"), std::string::npos);
  EXPECT_NE(yaml.find("size_mm: [118.8, 79.2]"), std::string::npos) << yaml.substr(0, 500);
  EXPECT_EQ(ttool::read_file(dir / "measured" / "board.pdf"), ttool::read_file(dir / "nominal" / "board.pdf"));
  EXPECT_EQ(ttool::read_file(dir / "measured" / "board.png"), ttool::read_file(dir / "nominal" / "board.png"));
}

TEST(BoardCli, BadOptionIsOneSentenceAndNonZero) {
  const auto dir = ttool::test::scratch_dir("board_cli_bad");
  const auto r = run_command(ttool_cmd("board --rows 7 --cols 5 --square 30 --marker 29 --out " + (dir / "b").string()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.output.rfind("error: ", 0), 0u) << r.output;
  EXPECT_NE(r.output.find("--marker"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "b" / "board.yaml"));
  const auto layout = run_command(ttool_cmd("board --layout hexagon --rows 7 --cols 5 --square 30 --marker 20 --out " +
                                            (dir / "c").string()));
  EXPECT_EQ(layout.exit_code, 1);
  EXPECT_NE(layout.output.find("--layout `hexagon`"), std::string::npos) << layout.output;
  const auto missing = run_command(ttool_cmd("board --rows 7"));
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.output.find("--cols"), std::string::npos) << missing.output;
}

}  // namespace
