// The building blocks of the drill-bit generators, the registry, the recipe reader and the
// parameter resolution: exact geometry where a closed form exists, and the errors a user meets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <string>

#include "test_data.hpp"
#include "ttool/core/error.hpp"
#include "ttool/mesh/mesh_qa.hpp"
#include "ttool/mesh/parametric/bit_parts.hpp"
#include "ttool/mesh/parametric/drill_bits.hpp"
#include "ttool/mesh/parametric/parametric_tool.hpp"
#include "ttool/mesh/parametric/slab_volume.hpp"
#include "ttool/mesh/parametric/swept_solid.hpp"
#include "ttool/mesh/parametric/toolset.hpp"
#include "ttool/mesh/parametric/typology_registry.hpp"
#include "ttool/mesh/preview.hpp"

namespace {

using namespace ttool::mesh;
using ttool::mesh::bits::kPi;
using ttool::mesh::bits::kTwoPi;

std::filesystem::path paper_recipe() { return ttool::test::source_dir() / "recipes/toolsets/ttool-paper.yaml"; }

// The error message of `f`, or "" when it does not throw ttool::Error.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ttool::Error& e) {
    return e.what();
  }
  return "";
}

std::filesystem::path write_recipe(const std::string& name, const std::string& text) {
  const auto path = ttool::test::scratch_dir(name) / "recipe.yaml";
  std::ofstream(path) << text;
  return path;
}

TEST(SweptSolid, RegularPrismIsClosedOutwardAndHasTheExactPolygonVolume) {
  const int n = 24;
  const double r = 5.0, h = 12.0;
  SweepGrid grid(fill_angles({0.0}, kTwoPi / n));
  ASSERT_EQ(grid.columns(), static_cast<std::size_t>(n));
  grid.add_ring(0.0, 0.0, std::vector<double>(n, r));
  grid.add_ring(0.0, h, std::vector<double>(n, r));
  const auto mesh = grid.build(0.0, h);
  EXPECT_EQ(mesh.faces.size(), grid.triangle_count());
  const auto qa = compute_mesh_qa(mesh);
  EXPECT_TRUE(qa.passes());
  const double exact = 0.5 * n * r * r * std::sin(kTwoPi / n) * h;  // inscribed n-gon prism
  EXPECT_NEAR(qa.volume_mm3, exact, 1e-9 * exact);
  EXPECT_NEAR(volume_between_heights(mesh, 2.0, 5.0), exact * 3.0 / h, 1e-9 * exact);
}

TEST(SweptSolid, TwistedRingsStayClosedAndKeepTheirVolumeToTheChordError) {
  // A hexagonal prism twisted by 90° over 40 rings: every section has the hexagon's area.
  const double half = 3.0, h = 20.0;
  const int n = 64, rings = 41;
  SweepGrid grid(fill_angles(bits::hex_corner_angles(0.0), kTwoPi / n));
  std::vector<double> radii;
  for (double phi : grid.column_angles()) radii.push_back(bits::hex_radius(phi, 2 * half, 0.0));
  for (int k = 0; k < rings; ++k) grid.add_ring(0.5 * kPi * k / (rings - 1), h * k / (rings - 1), radii);
  const auto mesh = grid.build(0.0, h);
  const auto details = compute_mesh_qa_details(mesh);
  EXPECT_TRUE(details.qa.passes()) << mesh_qa_problems(details).front();
  const double side = 2 * half / std::sqrt(3.0);
  const double hexagon = 3.0 * std::sqrt(3.0) / 2.0 * side * side;
  // Each ring turns by τ = 2.25°. Edges joining rings are chords of helices, inside by at most
  // 2 (1 − cos τ/2) of the area; and each twisted quad's two triangles differ from the smooth
  // surface by half the tetrahedron between its two diagonals, τ Δz e² / 12, which sums to
  // h P² τ / (12 n) for perimeter P in n equal edges.
  const double tau = bits::radians(90.0) / (rings - 1);
  const double perimeter = 6.0 * side;
  const double bound = hexagon * h * 2.0 * (1.0 - std::cos(tau / 2.0)) + h * perimeter * perimeter * tau / (12.0 * n);
  EXPECT_NEAR(details.qa.volume_mm3, hexagon * h, bound);
}

TEST(SweptSolid, RefusesRingsThatWouldMakeDegenerateFaces) {
  SweepGrid grid(fill_angles({0.0}, kTwoPi / 8));
  grid.add_ring(0.0, 1.0, std::vector<double>(8, 2.0));
  grid.add_ring(0.0, 1.0, std::vector<double>(8, 2.0));
  EXPECT_NE(error_of([&] { grid.build(0.0, 2.0); }).find("degenerate"), std::string::npos);
  EXPECT_NE(error_of([&] { grid.add_ring(0.0, 3.0, std::vector<double>(8, -1.0)); }).find("positive"), std::string::npos);
}

TEST(SweptSolid, FillAnglesKeepsRequiredAnglesAndTheMaximumStep) {
  const auto angles = fill_angles({0.3, 0.31, 2.0, -1.0}, 0.1);
  for (double a : {0.3, 0.31, 2.0, kTwoPi - 1.0}) {
    EXPECT_TRUE(std::any_of(angles.begin(), angles.end(), [&](double b) { return std::abs(a - b) < 1e-12; })) << a;
  }
  for (std::size_t i = 0; i < angles.size(); ++i) {
    const double next = i + 1 < angles.size() ? angles[i + 1] : angles.front() + kTwoPi;
    EXPECT_GT(next - angles[i], 0.0);
    EXPECT_LE(next - angles[i], 0.1 + 1e-12);
  }
}

TEST(BitParts, TwoFluteSectionAreaMatchesItsClosedForm) {
  const bits::TwoFluteSection section{16.0, 2.25, bits::radians(110.0)};
  // Midpoint quadrature of r(φ)²/2 with a million samples: error far below 1e-6 relative.
  const int samples = 1000000;
  double area = 0.0;
  for (int i = 0; i < samples; ++i) {
    const double r = section.radius_at(kTwoPi * (i + 0.5) / samples, 1.0);
    area += 0.5 * r * r * kTwoPi / samples;
  }
  EXPECT_NEAR(section.area(), area, 1e-6 * area);
  EXPECT_DOUBLE_EQ(section.radius_at(0.0, 1.0), 16.0);        // land
  EXPECT_DOUBLE_EQ(section.radius_at(kPi / 2, 1.0), 2.25);    // flute floor: the web
  EXPECT_DOUBLE_EQ(section.radius_at(kPi / 2, 0.0), 16.0);    // no flute before the run-out
}

TEST(BitParts, HexRadiusIsTheHexagonBoundary) {
  EXPECT_NEAR(bits::hex_radius(0.0, 10.0, 0.0), 10.0 / std::sqrt(3.0), 1e-12);  // corner
  EXPECT_NEAR(bits::hex_radius(kPi / 6, 10.0, 0.0), 5.0, 1e-12);               // flat
  EXPECT_NEAR(bits::hex_radius(kPi / 6 + 0.4, 10.0, 0.4), 5.0, 1e-12);
}

TEST(SlabVolume, CubeSlabsAreExact) {
  SweepGrid grid(fill_angles({kPi / 4, 3 * kPi / 4, 5 * kPi / 4, 7 * kPi / 4}, kTwoPi));
  ASSERT_EQ(grid.columns(), 4u);
  grid.add_ring(0.0, -1.0, std::vector<double>(4, std::sqrt(2.0)));
  grid.add_ring(0.0, 1.0, std::vector<double>(4, std::sqrt(2.0)));
  const auto cube = grid.build(-1.0, 1.0);  // the cube [-1, 1]^3
  EXPECT_NEAR(volume_between_heights(cube, -5.0, 5.0), 8.0, 1e-12);
  EXPECT_NEAR(volume_between_heights(cube, -0.5, 0.25), 4.0 * 0.75, 1e-12);
  EXPECT_NEAR(volume_between_heights(cube, 2.0, 3.0), 0.0, 1e-12);
}

TEST(ThreadedScrew, IsClosedAndEndsInItsTip) {
  bits::ScrewSpec screw;
  screw.z_base = 0.0;
  screw.z_tip = 10.0;
  screw.major_radius = 3.0;
  screw.thread_depth = 0.7;
  screw.pitch = 1.5;
  screw.taper_length = 4.0;
  const auto mesh = bits::threaded_screw(screw, 24, 24);
  EXPECT_EQ(mesh.faces.size(), bits::threaded_screw_triangles(screw, 24, 24));
  const auto qa = compute_mesh_qa(mesh);
  EXPECT_TRUE(qa.passes());
  EXPECT_DOUBLE_EQ(qa.bbox_max.z(), 10.0);
  // The crest column (half a turn) is on -x at the base and on +x 12 rings (half a pitch) up, both
  // in the straight part: the bbox spans the major diameter exactly.
  EXPECT_NEAR(qa.bbox_max.x() - qa.bbox_min.x(), 6.0, 1e-9);
}

TEST(Registry, ListsAllNineTypologiesAndReadsSizesFromIds) {
  EXPECT_EQ(typologies().size(), 9u);
  const Typology* auger = typology_of_id("auger_drill_bit_20_235");
  ASSERT_NE(auger, nullptr);
  EXPECT_EQ(auger->name, "auger_drill_bit");
  const auto dims = dimensions_from_id(*auger, "auger_drill_bit_20_235");
  EXPECT_DOUBLE_EQ(dims.at("diameter"), 20.0);
  EXPECT_DOUBLE_EQ(dims.at("length"), 235.0);
  EXPECT_DOUBLE_EQ(dimensions_from_id(*auger, "auger_drill_bit_6p5_101").at("diameter"), 6.5);
  const Typology* saber = typology_of_id("saber_saw_blade_makita_t_300");
  ASSERT_NE(saber, nullptr);
  EXPECT_DOUBLE_EQ(dimensions_from_id(*saber, "saber_saw_blade_makita_t_300").at("length"), 300.0);
  // chain_saw_blade and chain_swordsaw_blade share a prefix: the longer name wins.
  EXPECT_EQ(typology_of_id("chain_swordsaw_blade_200")->name, "chain_swordsaw_blade");
  EXPECT_EQ(typology_of_id("hammer_123"), nullptr);
  const std::string e = error_of([&] { dimensions_from_id(*auger, "auger_drill_bit_big"); });
  EXPECT_NE(e.find("auger_drill_bit_big"), std::string::npos) << e;
  EXPECT_NE(e.find("_<diameter>_<length>"), std::string::npos) << e;
}

TEST(Toolset, PaperRecipeListsTheElevenTtoolTools) {
  const Toolset toolset = read_toolset(paper_recipe());
  const std::vector<std::string> expected = {
      "auger_drill_bit_20_235",      "auger_drill_bit_34_235",       "brad_point_drill_bit_20_150",
      "twist_drill_bit_32_165",      "spade_drill_bit_25_150",       "self_feeding_bit_40_90",
      "self_feeding_bit_50_90",      "circular_saw_blade_makita_190", "saber_saw_blade_makita_t_300",
      "chain_saw_blade_f_250",       "chain_swordsaw_blade_200"};
  for (const auto& id : expected) EXPECT_NE(toolset.find(id), nullptr) << id;
  EXPECT_EQ(toolset.tools.size(), expected.size());
  // Every drill-bit value says where it comes from.
  for (const auto& tool : toolset.tools) {
    if (typology_named(tool.typology, "test").has_defaults) continue;
    for (const auto& [key, value] : tool.params) EXPECT_FALSE(value.source.empty()) << tool.id << " " << key;
  }
  EXPECT_EQ(toolset.sha256.size(), 64u);
}

TEST(Toolset, TypoInAKeyNamesTheFileTheLineAndTheValidKeys) {
  const auto path = write_recipe("typo", R"(format_version: 1
name: mine
tools:
  - id: spade_drill_bit_25_150
    typology: spade_drill_bit
    params:
      hex_across_flats: 6.35
      paddle_thicknes: {value: 2.5, source: "my caliper"}
)");
  const std::string e = error_of([&] { read_toolset(path); });
  EXPECT_NE(e.find(path.string() + ":8:"), std::string::npos) << e;
  EXPECT_NE(e.find("paddle_thicknes"), std::string::npos) << e;
  EXPECT_NE(e.find("valid keys:"), std::string::npos) << e;
  EXPECT_NE(e.find("paddle_thickness"), std::string::npos) << e;
}

TEST(Toolset, RefusesIdSizesAsParametersMissingValuesAndUnknownTypologies) {
  const std::string head = "format_version: 1\nname: mine\ntools:\n";
  const std::string spade_params =
      "      hex_across_flats: 6.35\n      paddle_thickness: 2.5\n      shoulder_length: 10\n"
      "      paddle_length: 22\n      point_length: 13\n      point_width: 7\n      spur_height: 3\n"
      "      spur_width: 3.5\n";
  const std::string size_given = error_of([&] {
    read_toolset(write_recipe("size", head + "  - id: spade_drill_bit_25_150\n    params:\n" + spade_params +
                                          "      diameter: 26\n"));
  });
  EXPECT_NE(size_given.find(":14:"), std::string::npos) << size_given;
  EXPECT_NE(size_given.find("comes from the tool id"), std::string::npos) << size_given;

  const std::string missing = error_of([&] {
    read_toolset(write_recipe("missing", head + "  - id: spade_drill_bit_25_150\n    params:\n      hex_across_flats: 6.35\n"));
  });
  EXPECT_NE(missing.find("lacks parameters paddle_thickness"), std::string::npos) << missing;

  const std::string typology = error_of(
      [&] { read_toolset(write_recipe("typology", head + "  - id: spade_drill_bit_25_150\n    typology: spade\n")); });
  EXPECT_NE(typology.find(":5:"), std::string::npos) << typology;
  EXPECT_NE(typology.find("not a typology"), std::string::npos) << typology;

  const std::string twice = error_of([&] {
    const std::string tool = "  - id: spade_drill_bit_25_150\n    params:\n" + spade_params;
    read_toolset(write_recipe("twice", head + tool + tool));
  });
  EXPECT_NE(twice.find("listed twice"), std::string::npos) << twice;

  const std::string not_a_number = error_of([&] {
    read_toolset(write_recipe("nan", head + "  - id: spade_drill_bit_25_150\n    params:\n      hex_across_flats: wide\n"));
  });
  EXPECT_NE(not_a_number.find("not a number"), std::string::npos) << not_a_number;

  const std::string bad_yaml = error_of([&] { read_toolset(write_recipe("yaml", head + "  - id: [unclosed\n")); });
  EXPECT_NE(bad_yaml.find("not valid YAML"), std::string::npos) << bad_yaml;
}

TEST(ParametricTool, RecipeValuesCarryTheirSourcesAndCommandLineOverridesWin) {
  const Toolset toolset = read_toolset(paper_recipe());
  const auto tool = resolve_parametric_tool("auger_drill_bit_20_235", &toolset, {parse_param_option("flight_pitch=24")});
  EXPECT_DOUBLE_EQ(tool.params.get("diameter"), 20.0);
  EXPECT_DOUBLE_EQ(tool.params.get("flight_pitch"), 24.0);
  const auto& params = tool.provenance.at("parameters");
  EXPECT_EQ(params.at("diameter").at("source"), "tool id");
  EXPECT_EQ(params.at("flight_pitch").at("source"), "command line (--param)");
  EXPECT_NE(params.at("hex_across_flats").at("source").get<std::string>().find("7/16"), std::string::npos);
  EXPECT_EQ(tool.provenance.at("recipe").at("sha256"), toolset.sha256);
  EXPECT_EQ(tool.provenance.at("typology"), "auger_drill_bit");
  EXPECT_EQ(params.size(), auger_drill_bit_params().size());
}

TEST(ParametricTool, AToolNotInTheRecipeTakesATemplateAndItsOwnSizes) {
  const Toolset toolset = read_toolset(paper_recipe());
  const auto tool = resolve_parametric_tool("auger_drill_bit_26_300", &toolset, {parse_param_option("flight_length=215")});
  EXPECT_DOUBLE_EQ(tool.params.get("diameter"), 26.0);
  EXPECT_DOUBLE_EQ(tool.params.get("length"), 300.0);
  EXPECT_EQ(tool.provenance.at("recipe").at("template_tool"), "auger_drill_bit_20_235");
  const auto mesh = generate_parametric_tool(tool, GenerationOptions{});
  const auto qa = compute_mesh_qa(mesh);
  EXPECT_TRUE(qa.passes());
  EXPECT_NEAR(qa.bbox_max.z(), 300.0, 1e-6);
  EXPECT_NEAR(qa.bbox_max.x() - qa.bbox_min.x(), 26.0, 0.05);
}

TEST(ParametricTool, CommandLineErrorsNameTheOptionAndTheFix) {
  EXPECT_NE(error_of([] { parse_param_option("flight_pitch"); }).find("key=value"), std::string::npos);
  EXPECT_NE(error_of([] { parse_param_option("flight_pitch=fast"); }).find("not a number"), std::string::npos);
  const Toolset toolset = read_toolset(paper_recipe());
  const std::string size = error_of(
      [&] { resolve_parametric_tool("auger_drill_bit_20_235", &toolset, {parse_param_option("diameter=21")}); });
  EXPECT_NE(size.find("comes from its id"), std::string::npos) << size;
  const std::string typo = error_of(
      [&] { resolve_parametric_tool("auger_drill_bit_20_235", &toolset, {parse_param_option("flight_pich=21")}); });
  EXPECT_NE(typo.find("valid keys: diameter, length, flight_pitch"), std::string::npos) << typo;
  const std::string no_values = error_of([] { resolve_parametric_tool("twist_drill_bit_10_133", nullptr); });
  EXPECT_NE(no_values.find("point_angle"), std::string::npos) << no_values;
  EXPECT_NE(no_values.find("--toolset"), std::string::npos) << no_values;
  const std::string unknown = error_of([] { resolve_parametric_tool("hammer_20", nullptr); });
  EXPECT_NE(unknown.find("does not start with a typology"), std::string::npos) << unknown;
}

TEST(DrillBits, AllParametersFromTheCommandLineMakeAValidTool) {
  std::vector<ParamOverride> values;
  for (const char* kv : {"point_angle=135", "helix_angle=25", "web_thickness=1.4", "flute_width=100",
                         "shank_diameter=10", "shank_length=40", "flute_runout=6"}) {
    values.push_back(parse_param_option(kv));
  }
  const auto tool = resolve_parametric_tool("twist_drill_bit_10_133", nullptr, values);
  const auto qa = compute_mesh_qa(generate_parametric_tool(tool, GenerationOptions{}));
  EXPECT_TRUE(qa.passes());
  EXPECT_NEAR(qa.bbox_max.x() - qa.bbox_min.x(), 10.0, 0.05);
  EXPECT_NEAR(qa.bbox_max.z() - qa.bbox_min.z(), 133.0, 1e-6);
}

TEST(DrillBits, TriangleBudgetIsAnUpperBoundAndTooSmallABudgetIsRefused) {
  const Toolset toolset = read_toolset(paper_recipe());
  const auto tool = resolve_parametric_tool("brad_point_drill_bit_20_150", &toolset);
  GenerationOptions small;
  small.triangle_budget = 8000;
  const auto mesh = generate_parametric_tool(tool, small);
  EXPECT_LE(mesh.faces.size(), 8000u);
  EXPECT_GT(mesh.faces.size(), 4000u);  // the budget is used, not wasted
  const auto qa = compute_mesh_qa(mesh);
  EXPECT_TRUE(qa.passes());
  EXPECT_NEAR(qa.bbox_max.x() - qa.bbox_min.x(), 20.0, 0.05);
  GenerationOptions tiny;
  tiny.triangle_budget = 300;
  const std::string e = error_of([&] { generate_parametric_tool(tool, tiny); });
  EXPECT_NE(e.find("raise --triangles"), std::string::npos) << e;
}

TEST(DrillBits, InconsistentParametersNameTheToolAndTheRule) {
  const Toolset toolset = read_toolset(paper_recipe());
  const std::string shank = error_of([&] {
    generate_parametric_tool(
        resolve_parametric_tool("twist_drill_bit_32_165", &toolset, {parse_param_option("shank_diameter=40")}), {});
  });
  EXPECT_NE(shank.find("twist_drill_bit_32_165"), std::string::npos) << shank;
  EXPECT_NE(shank.find("shank_diameter <= diameter"), std::string::npos) << shank;
  const std::string negative = error_of([&] {
    generate_parametric_tool(
        resolve_parametric_tool("spade_drill_bit_25_150", &toolset, {parse_param_option("paddle_thickness=-1")}), {});
  });
  EXPECT_NE(negative.find("paddle_thickness"), std::string::npos) << negative;
  EXPECT_NE(negative.find("positive"), std::string::npos) << negative;
}

TEST(Preview, DrawsFourShadedViewsWithTextAndIsDeterministic) {
  const Toolset toolset = read_toolset(paper_recipe());
  const auto mesh = generate_parametric_tool(resolve_parametric_tool("self_feeding_bit_40_90", &toolset), {});
  PreviewOptions options;
  options.text = {"self_feeding_bit_40_90", "diameter 40 mm, length 90 mm"};
  const cv::Mat image = render_preview(mesh, options);
  ASSERT_EQ(image.cols, 640);
  ASSERT_EQ(image.rows, 480);
  // Each quadrant below the text holds one view: a good share of its pixels is model, and the
  // model is shaded (several grey levels), not a flat silhouette.
  const int header = 18 * 2 + 8;
  for (int q = 0; q < 4; ++q) {
    const int h = (480 - header) / 2;
    const cv::Rect cell((q % 2) * 320, header + (q / 2) * h, 320, h);
    cv::Mat grey;
    cv::cvtColor(image(cell), grey, cv::COLOR_BGR2GRAY);
    const double model_share = cv::countNonZero(grey < 235) / static_cast<double>(cell.area());
    double lo = 0.0, hi = 0.0;
    cv::minMaxLoc(grey, &lo, &hi, nullptr, nullptr, grey < 235);
    EXPECT_GT(model_share, 0.05) << "view " << q;
    EXPECT_GT(hi - lo, 40.0) << "view " << q;
  }
  const cv::Mat again = render_preview(mesh, options);
  EXPECT_EQ(cv::norm(image, again, cv::NORM_INF), 0.0);
  const auto path = ttool::test::scratch_dir("preview") / "self_feeding.png";
  write_preview_png(mesh, options, path);
  EXPECT_GT(std::filesystem::file_size(path), 1000u);
  EXPECT_NE(error_of([&] { render_preview(ttool::TriangleMesh{}, options); }).find("no faces"), std::string::npos);
}

}  // namespace
