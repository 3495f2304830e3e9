// End-to-end tests of the `ttool` executable, run the way a user runs it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "run_command.hpp"
#include "test_data.hpp"

namespace {

using ttool::test::run_command;

std::string ttool_cmd(const std::string& args) { return std::string(TTOOL_EXE) + " " + args; }

TEST(Cli, VersionPrintsProjectVersion) {
  const auto r = run_command(ttool_cmd("--version"));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("ttool 0."), std::string::npos) << r.output;
}

TEST(Cli, HelpShowsExamplesAndEveryStage) {
  const auto r = run_command(ttool_cmd("--help"));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("Examples:"), std::string::npos);
  for (const char* stage : {"demo", "scan", "scale", "mesh", "render", "track", "library", "board"}) {
    EXPECT_NE(r.output.find(stage), std::string::npos) << "help does not list " << stage;
  }
}

TEST(Cli, UnknownOptionFailsWithNonZeroExit) {
  const auto r = run_command(ttool_cmd("library list --library . --no-such-option"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("no-such-option"), std::string::npos) << r.output;
}

TEST(Cli, MissingLibraryIsOneClearSentence) {
  const auto dir = ttool::test::scratch_dir("missing");
  const auto r = run_command(ttool_cmd("library show some_tool --library " + (dir / "nowhere").string()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.output.rfind("error: ", 0), 0u) << r.output;
  EXPECT_NE(r.output.find("nowhere"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

}  // namespace

namespace {

// Stages whose issues have not landed say so in one sentence and exit non-zero.
// Remove a stage from this list when it is built.
TEST(Cli, StagesNotBuiltYetSaySoAndFail) {
  for (const char* stage : {"scale"}) {
    const auto r = ttool::test::run_command(ttool_cmd(stage));
    EXPECT_EQ(r.exit_code, 3) << stage;
    EXPECT_NE(r.output.find("is not built yet"), std::string::npos) << stage << ": " << r.output;
  }
}

}  // namespace
