// Recipe files: the shipped recipes read, and every wrong key or value is reported with the file,
// the line and the key.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "test_data.hpp"
#include "ttool/core/camera_io.hpp"
#include "ttool/core/error.hpp"
#include "ttool/render/recipe.hpp"

namespace tr = ttool::render;

namespace {

const std::filesystem::path kRecipes = ttool::test::source_dir() / "recipes" / "render";

// The message of the ttool::Error that parsing `text` throws ("" when it does not throw).
std::string parse_error(const std::string& text, const std::filesystem::path& file = "/tmp/r/test.yaml") {
  try {
    tr::parse_recipe(text, file);
  } catch (const ttool::Error& e) {
    return e.what();
  }
  return "";
}

const char* kMinimal =
    "kind: classifier\n"
    "camera:\n"
    "  inline: {model: pinhole, width: 64, height: 48, fx: 50, fy: 50, cx: 31.5, cy: 23.5}\n";

// Unsets a variable for one test and restores it after.
class ScopedUnset {
 public:
  explicit ScopedUnset(const char* name) : name_(name) {
    if (const char* v = std::getenv(name)) saved_ = v;
    unsetenv(name);
  }
  ~ScopedUnset() {
    if (!saved_.empty()) setenv(name_, saved_.c_str(), 1);
  }

 private:
  const char* name_;
  std::string saved_;
};

}  // namespace

TEST(RecipeParse, ShippedRecipesReadWithoutRealData) {
  ScopedUnset unset("TTOOL_REAL_DATA");
  for (const char* name : {"classifier.yaml", "capture.yaml", "sequence.yaml"}) {
    const tr::Recipe r = tr::read_recipe(kRecipes / name);
    EXPECT_EQ(r.camera_source, "inline") << name;
    EXPECT_TRUE(r.lighting.hdri_maps.empty()) << name;
    EXPECT_DOUBLE_EQ(r.lighting.procedural_probability, 1.0) << name;
  }
  const tr::Recipe classifier = tr::read_recipe(kRecipes / "classifier.yaml");
  EXPECT_EQ(classifier.kind, tr::RecipeKind::classifier);
  EXPECT_EQ(classifier.output_camera().width(), 384);
  EXPECT_EQ(classifier.output_camera().height(), 384);
  const tr::Recipe capture = tr::read_recipe(kRecipes / "capture.yaml");
  EXPECT_EQ(capture.images_per_scene(), 28);
  EXPECT_EQ(capture.capture.board_yaml, (kRecipes / "board.yaml").lexically_normal());
  EXPECT_EQ(tr::read_recipe(kRecipes / "sequence.yaml").images_per_scene(), 60);
}

// The inline fallback camera is TTool's calibration, value for value.
TEST(RecipeParse, InlineCameraEqualsTheTtoolCalibration) {
  TTOOL_REAL_DATA_OR_SKIP(data);
  setenv("TTOOL_REAL_DATA", data.c_str(), 1);
  const tr::Recipe with_file = tr::read_recipe(kRecipes / "classifier.yaml");
  EXPECT_EQ(with_file.camera_source, (data / "ttool" / "calibration_orange_A_1280_720_r.yml").lexically_normal().string());
  EXPECT_EQ(with_file.lighting.hdri_maps.size(), 10u);
  ScopedUnset unset("TTOOL_REAL_DATA");
  const tr::Recipe inline_camera = tr::read_recipe(kRecipes / "classifier.yaml");
  const ttool::Camera& a = with_file.camera;
  const ttool::Camera& b = inline_camera.camera;
  EXPECT_EQ(a.model(), b.model());
  EXPECT_EQ(a.width(), b.width());
  EXPECT_NEAR(a.fx(), b.fx(), 1e-12);
  EXPECT_NEAR(a.fy(), b.fy(), 1e-12);
  EXPECT_NEAR(a.cx(), b.cx(), 1e-12);
  EXPECT_NEAR(a.cy(), b.cy(), 1e-12);
  ASSERT_EQ(a.distortion().size(), b.distortion().size());
  for (std::size_t i = 0; i < a.distortion().size(); ++i) EXPECT_NEAR(a.distortion()[i], b.distortion()[i], 1e-15);
}

TEST(RecipeParse, UnknownKeyNamesFileLineAndKey) {
  const std::string text = std::string(kMinimal) + "render:\n  samples_per_pixel: 4\n  samples_per_pixle: 8\n";
  const std::string message = parse_error(text);
  EXPECT_NE(message.find("/tmp/r/test.yaml:6:"), std::string::npos) << message;
  EXPECT_NE(message.find("render.samples_per_pixle"), std::string::npos) << message;
  EXPECT_NE(message.find("samples_per_pixel"), std::string::npos) << message;  // lists the allowed keys
}

TEST(RecipeParse, WrongValuesNameFileLineAndKey) {
  struct Case {
    std::string extra;
    std::string line;
    std::string key;
  };
  const std::vector<Case> cases = {
      {"render:\n  samples_per_pixel: many\n", ":5:", "render.samples_per_pixel"},
      {"render:\n  samples_per_pixel: 0\n", ":5:", "render.samples_per_pixel"},
      {"lighting:\n  intensity: [2, 1]\n", ":5:", "lighting.intensity"},
      {"output:\n  format: tiff\n", ":5:", "output.format"},
      {"output:\n  crop: [0, 0, 100, 10]\n", ":5:", "output.crop"},
      {"classifier:\n  mount:\n    chuck_mm: [1, 2]\n", ":6:", "classifier.mount.chuck_mm"},
      {"classifier:\n  mount:\n    fixed_typologies: chain_saw_blade\n", ":6:", "classifier.mount.fixed_typologies"},
      {"classifier:\n  mount:\n    fixed_roll_deg: [120, 60]\n", ":6:", "classifier.mount.fixed_roll_deg"},
      {"classifier:\n  augment:\n    blur_probability: 2\n", ":6:", "classifier.augment.blur_probability"},
      {"tools: [Bad-Id]\n", ":4:", "tools"},
      {"capture:\n  board: b.yaml\n", ":4:", "capture"},  // another kind's section
      {"lighting:\n  hdri_folder: /nonexistent/hdri\n", ":5:", "lighting.hdri_folder"},
  };
  for (const Case& c : cases) {
    const std::string message = parse_error(std::string(kMinimal) + c.extra);
    EXPECT_NE(message.find("/tmp/r/test.yaml" + c.line), std::string::npos) << c.extra << " -> " << message;
    EXPECT_NE(message.find("'" + c.key), std::string::npos) << c.extra << " -> " << message;
  }
}

TEST(RecipeParse, KindAndCaptureBoardAreRequired) {
  EXPECT_NE(parse_error("kind: painting\n").find("'kind'"), std::string::npos);
  const std::string message = parse_error(
      "kind: capture\ncamera:\n  inline: {model: pinhole, width: 64, height: 48, fx: 50, fy: 50, cx: 31.5, cy: 23.5}\n"
      "capture:\n  distance_mm: [300, 400]\n");
  EXPECT_NE(message.find("capture.board"), std::string::npos) << message;
  EXPECT_NE(parse_error("kind: classifier\n").find("camera.inline"), std::string::npos);
  EXPECT_NE(parse_error("kind: [classifier\n").find("is not valid YAML"), std::string::npos);
}

TEST(RecipeParse, PathsAreRelativeToTheRecipeAndVariablesExpand) {
  const auto dir = ttool::test::scratch_dir("paths");
  std::filesystem::create_directories(dir / "maps");
  std::ofstream(dir / "maps" / "b.hdr") << "x";
  std::ofstream(dir / "maps" / "a.exr") << "x";
  std::ofstream(dir / "maps" / "notes.txt") << "x";
  const std::string body = std::string(kMinimal) + "lighting:\n  hdri_folder: maps\n";
  const tr::Recipe relative = tr::parse_recipe(body, dir / "r.yaml");
  ASSERT_EQ(relative.lighting.hdri_maps.size(), 2u);
  EXPECT_EQ(relative.lighting.hdri_maps[0].filename(), "a.exr");  // sorted, other files ignored
  setenv("TTOOL_RECIPE_TEST_DIR", dir.c_str(), 1);
  const tr::Recipe expanded =
      tr::parse_recipe(std::string(kMinimal) + "lighting:\n  hdri_folder: ${TTOOL_RECIPE_TEST_DIR}/maps\n", "/elsewhere/r.yaml");
  EXPECT_EQ(expanded.lighting.hdri_maps, relative.lighting.hdri_maps);
  unsetenv("TTOOL_RECIPE_TEST_DIR");
  // An unset variable means "not available here": procedural lighting, no error.
  const tr::Recipe unset =
      tr::parse_recipe(std::string(kMinimal) + "lighting:\n  hdri_folder: ${TTOOL_RECIPE_TEST_DIR}/maps\n", "/elsewhere/r.yaml");
  EXPECT_TRUE(unset.lighting.hdri_maps.empty());
}
