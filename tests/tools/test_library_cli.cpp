// The library commands end to end: a parametric tool goes in, validates, and a tampered model
// is caught by `ttool library validate`.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <cmath>
#include <string>

#include "run_command.hpp"
#include "test_data.hpp"
#include "ttool/core/library.hpp"
#include "ttool/core/mesh_io.hpp"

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

// A bit-like frustum lying along the file's +x: 20 mm square at x = 0, 6 mm square at the tip,
// x = 150. Imported with --canonical-frame +x it stands on +z with its origin at the held end.
TEST(LibraryCli, AddMeshCanonicalFramePosesTheModelLikeItsTypology) {
  const auto dir = ttool::test::scratch_dir("import_canonical");
  const auto obj = dir / "frustum.obj";
  {
    std::ofstream out(obj);
    // Written as (Z, X, Y) of a z-long frustum: a proper rotation, so the box winding stays outward.
    const double half[2] = {10.0, 3.0};
    for (int end = 0; end < 2; ++end) {
      const double h = half[end];
      const double corners[4][2] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
      for (const auto& c : corners) out << "v " << 150.0 * end + 40.0 << " " << c[0] + 5.0 << " " << c[1] - 7.0 << "\n";
    }
    out << "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";
  }
  const std::string lib = (dir / "library").string();
  const std::string add = "library add-mesh " + obj.string() + " --id twist_drill_bit_frustum --library " + lib;
  auto r = run_command(ttool_cmd(add + " --canonical-frame +x 2>&1"));
  EXPECT_NE(r.output.find("needs a --typology"), std::string::npos) << r.output;
  EXPECT_EQ(r.exit_code, 1);
  r = run_command(ttool_cmd(add + " --typology twist_drill_bit --canonical-frame +q 2>&1"));
  EXPECT_NE(r.output.find("not an axis direction"), std::string::npos) << r.output;
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_FALSE(std::filesystem::exists(dir / "library" / "library.json"));

  r = run_command(ttool_cmd(add + " --typology twist_drill_bit --canonical-frame +x 2>&1"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto library = ttool::ToolLibrary::open(lib);
  const auto entry = library.get("twist_drill_bit_frustum");
  EXPECT_NEAR(entry.nominal_dimensions_mm.at("length"), 150.0, 1e-3);
  EXPECT_NEAR(entry.nominal_dimensions_mm.at("diameter"), 2.0 * std::hypot(10.0, 10.0), 1e-3);
  EXPECT_NEAR(entry.qa.bbox_min.z(), 0.0, 1e-3);
  EXPECT_NEAR(entry.qa.bbox_max.z(), 150.0, 1e-3);
  const ttool::TriangleMesh model = ttool::read_mesh(library.model_path("twist_drill_bit_frustum"));
  for (const auto& v : model.vertices) {
    // The narrow end is the tip, on the axis at z = 150.
    const double half = v.z() > 75.0 ? 3.0 : 10.0;
    EXPECT_NEAR(std::max(std::abs(v.x()), std::abs(v.y())), half, 1e-3) << v.transpose();
  }
  EXPECT_EQ(entry.provenance["canonical_frame"]["tip_direction_in_file"], "+x");
  r = run_command(ttool_cmd("library validate --library " + lib));
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

}  // namespace
