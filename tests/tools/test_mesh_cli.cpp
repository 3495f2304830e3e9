// `ttool mesh` on WORKDIRs it cannot use: one sentence naming what is wrong, and the library is
// never created or touched.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "run_command.hpp"
#include "test_data.hpp"
#include "ttool/core/atomic_file.hpp"

namespace {

namespace fs = std::filesystem;
using ttool::test::run_command;

std::string ttool_cmd(const std::string& args) { return std::string(TTOOL_EXE) + " " + args; }

TEST(MeshCli, WorkdirWithoutAScanSaysToRunTheScanFirstAndWritesNoLibrary) {
  const fs::path dir = ttool::test::scratch_dir("mesh_cli_no_scan");
  fs::create_directories(dir / "work");
  const auto r = run_command(ttool_cmd("mesh " + (dir / "work").string() + " --tool twist_drill_bit_8_120 --library " +
                                       (dir / "lib").string()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("scan.json is missing; run `ttool scan"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "lib"));
}

TEST(MeshCli, ScanWithoutScaleIsRefusedBecauseTheLibraryIsInMillimetres) {
  const fs::path dir = ttool::test::scratch_dir("mesh_cli_no_scale");
  fs::create_directories(dir / "work");
  ttool::write_file_atomic(dir / "work" / "scan.json", R"({"format": "ttool-scan", "metric": false})");
  const auto r = run_command(ttool_cmd("mesh " + (dir / "work").string() + " --tool twist_drill_bit_8_120 --library " +
                                       (dir / "lib").string()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("has no metric scale"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "lib"));
}

TEST(MeshCli, ToolIdWithoutAKnownTypologyNamesTheId) {
  const fs::path dir = ttool::test::scratch_dir("mesh_cli_typology");
  fs::create_directories(dir / "work");
  const auto r = run_command(ttool_cmd("mesh " + (dir / "work").string() + " --tool my_thing --library " +
                                       (dir / "lib").string()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("my_thing"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "lib"));
}

}  // namespace
