// Clutter on the table of a capture (`capture.clutter_objects`): objects that stand on the table,
// clear of the stand and the tool, in the same place in every photo of a scene.
#include <gtest/gtest.h>

#include <cmath>

#include "../../render/src/recipe/recipe_internal.hpp"
#include "board_texture_fixture.hpp"
#include "test_data.hpp"
#include "ttool/render/image_output.hpp"
#include "ttool/render/recipe.hpp"
#include "ttool/render/shapes.hpp"

namespace tr = ttool::render;

namespace {

tr::Recipe capture_recipe(int clutter) {
  return tr::parse_recipe(
      "kind: capture\nseed: 9\n"
      "camera:\n  inline: {model: pinhole, width: 160, height: 120, fx: 150, fy: 150, cx: 80, cy: 60}\n"
      "render: {samples_per_pixel: 1, max_bounces: 1}\n"
      "capture:\n  board: board.yaml\n  rings: [{elevation_deg: 30, views: 4}]\n  clutter_objects: " + std::to_string(clutter) + "\n",
      ttool::test::source_dir() / "recipes" / "render" / "test.yaml");
}

tr::RecipeInputs rod_on_a_board(const std::filesystem::path& dir) {
  tr::RecipeInputs inputs;
  tr::RecipeTool rod;
  rod.id = "rod_bit_10_150";
  rod.typology = "twist_drill_bit";
  rod.obj_id = 1;
  ttool::TriangleMesh mesh = tr::make_cylinder(5.0, 150.0, 24);
  for (const auto& v : mesh.vertices) rod.bounds.extend(v);
  rod.mesh = std::make_shared<const ttool::TriangleMesh>(std::move(mesh));
  inputs.tools.push_back(rod);
  inputs.board = ttool::test::plain_board_texture(dir, 4, 4);
  return inputs;
}

}  // namespace

TEST(CaptureClutter, ObjectsStandOnTheTableClearOfTheStandAndStayPut) {
  const auto dir = ttool::test::scratch_dir("capture_clutter");
  const tr::RecipeInputs inputs = rod_on_a_board(dir);
  const auto plain = tr::recipe_detail::sample_capture_frame(capture_recipe(0), inputs, {0, 0, 0});
  const tr::Recipe recipe = capture_recipe(5);
  const auto first = tr::recipe_detail::sample_capture_frame(recipe, inputs, {0, 0, 0});
  const auto third = tr::recipe_detail::sample_capture_frame(recipe, inputs, {2, 0, 2});
  ASSERT_EQ(first.scene.objects.size(), plain.scene.objects.size() + 5);
  ASSERT_EQ(third.scene.objects.size(), first.scene.objects.size());
  // Nothing else moved: the same tool, page, table and stand as without clutter.
  for (std::size_t i = 0; i < plain.scene.objects.size(); ++i) {
    EXPECT_TRUE(first.scene.objects[i].world_from_model.isApprox(plain.scene.objects[i].world_from_model)) << i;
  }
  const Eigen::Vector2d centre(87.5, 125.0);  // the stand, at the board's centre
  // The stand is 30 mm square (the rod is thinner than 30 - 16 mm): its half diagonal, + 25 mm.
  const double keep_out = 30.0 * M_SQRT1_2 + 25.0;
  for (std::size_t i = plain.scene.objects.size(); i < first.scene.objects.size(); ++i) {
    const auto& object = first.scene.objects[i];
    EXPECT_TRUE(object.world_from_model.isApprox(third.scene.objects[i].world_from_model)) << "object " << i << " moved";
    EXPECT_EQ(object.instance_id, 0) << "clutter is not labelled";
    double nearest = 1e9, top = 0.0, bottom = -1e9;
    for (const auto& v : object.mesh->vertices) {
      const Eigen::Vector3d w = object.world_from_model * v;
      nearest = std::min(nearest, (w.head<2>() - centre).norm());
      top = std::min(top, w.z());
      bottom = std::max(bottom, w.z());
    }
    EXPECT_GT(nearest, keep_out) << "object " << i;
    // Every other object stands on the page (-12.5 … 187.5 × -12.5 … 262.5), where it hides markers.
    const Eigen::Vector3d at = object.world_from_model.translation();
    if ((i - plain.scene.objects.size()) % 2 == 0) {
      EXPECT_TRUE(at.x() > -12.5 && at.x() < 187.5 && at.y() > -12.5 && at.y() < 262.5) << "object " << i << " is off the page";
    }
    EXPECT_NEAR(bottom, 0.0, 1e-9) << "object " << i << " does not stand on the table";
    EXPECT_GE(top, -50.0 - 1e-9) << "object " << i;
    EXPECT_LE(top, -8.0 + 1e-9) << "object " << i;
  }
}

TEST(CaptureClutter, TooManyObjectsIsARecipeError) {
  try {
    capture_recipe(21);
    FAIL() << "21 objects were accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("clutter_objects"), std::string::npos) << e.what();
  }
}
