// The library commands end to end: a parametric tool goes in, validates, and a tampered model
// is caught by `ttool library validate`.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "run_command.hpp"
#include "test_data.hpp"

namespace {

using ttool::test::run_command;

std::string ttool_cmd(const std::string& args) { return std::string(TTOOL_EXE) + " " + args; }

std::string recipe() { return (ttool::test::source_dir() / "recipes/toolsets/ttool-paper.yaml").string(); }

TEST(LibraryCli, ValidateAcceptsAFreshToolAndRejectsATamperedModel) {
  const auto dir = ttool::test::scratch_dir("lib");
  const std::string lib = (dir / "library").string();
  auto r = run_command(ttool_cmd("library add-parametric twist_drill_bit_32_165 --toolset " + recipe() +
                                 " --triangles 8000 --no-tracker-model --library " + lib));
  ASSERT_EQ(r.exit_code, 0) << r.output;

  r = run_command(ttool_cmd("library validate --library " + lib));
  EXPECT_EQ(r.exit_code, 0) << r.output;

  r = run_command(ttool_cmd("library list --library " + lib));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("twist_drill_bit_32_165"), std::string::npos) << r.output;

  // One changed coordinate digit is enough: the stored sha256 no longer matches.
  const auto model = dir / "library" / "twist_drill_bit_32_165" / "model.obj";
  std::string text;
  {
    std::ifstream in(model);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto pos = text.find("\nv ");
  ASSERT_NE(pos, std::string::npos);
  const auto digit = text.find_first_of("123456789", pos + 3);
  text[digit] = text[digit] == '9' ? '8' : static_cast<char>(text[digit] + 1);
  std::ofstream(model, std::ios::trunc) << text;

  r = run_command(ttool_cmd("library validate --library " + lib));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("twist_drill_bit_32_165"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sha256"), std::string::npos) << r.output;
}

TEST(LibraryCli, AddMeshImportsAMetreFileInMillimetres) {
  const auto dir = ttool::test::scratch_dir("import");
  const auto obj = dir / "box_m.obj";
  // A 0.02 x 0.03 x 0.05 m box, outward faces.
  std::ofstream(obj) << "v 0 0 0\nv 0.02 0 0\nv 0.02 0.03 0\nv 0 0.03 0\n"
                        "v 0 0 0.05\nv 0.02 0 0.05\nv 0.02 0.03 0.05\nv 0 0.03 0.05\n"
                        "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\n"
                        "f 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";
  const std::string lib = (dir / "library").string();
  auto r = run_command(ttool_cmd("library add-mesh " + obj.string() + " --id box_20_30_50 --units m --library " + lib));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_command(ttool_cmd("library show box_20_30_50 --library " + lib));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // 20 x 30 x 50 mm = 30000 mm^3; OpenMesh reads coordinates as float (7 digits), hence 0.05 mm^3.
  const auto tool = nlohmann::json::parse(r.output);
  EXPECT_NEAR(tool["qa"]["volume_mm3"].get<double>(), 30000.0, 0.05);
  EXPECT_EQ(tool["source"], "imported");
  r = run_command(ttool_cmd("library validate --library " + lib));
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

}  // namespace
