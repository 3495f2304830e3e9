// Recipe frames: deterministic per image whatever the threads, masks consistent with depth, the
// tool where each recipe promises it, capture cameras and sequence occlusion as specified.
// Tiny images (96 px, 2 spp) keep this fast.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>

#include "board_texture_fixture.hpp"
#include "test_data.hpp"
#include "ttool/render/image_output.hpp"
#include "ttool/render/recipe.hpp"
#include "ttool/render/recipe_frame.hpp"
#include "ttool/render/shapes.hpp"
#include "../../render/src/recipe/recipe_internal.hpp"

namespace tr = ttool::render;

namespace {

const char* kCamera =
    "camera:\n"
    "  inline: {model: radtan, width: 1280, height: 720, fx: 561.797, fy: 561.460, cx: 643.494, cy: 344.306,\n"
    "           distortion: [-0.247763, 0.0745897, 0.000200104, 0.000234762, -0.0105101]}\n"
    "render: {samples_per_pixel: 2, max_bounces: 3}\n";

tr::Recipe recipe_of(const std::string& text) { return tr::parse_recipe(text, ttool::test::source_dir() / "recipes" / "render" / "test.yaml"); }

tr::Recipe classifier_recipe(const std::string& extra = "") {
  return recipe_of(std::string("kind: classifier\nseed: 7\n") + kCamera +
                   "output: {crop: [280, 0, 720, 720], size: [96, 96]}\n"
                   "classifier: {images_per_scene: 3}\n" + extra);
}

tr::RecipeTool make_tool(const std::string& id, const std::string& typology, ttool::TriangleMesh mesh, int obj_id) {
  tr::RecipeTool tool;
  tool.id = id;
  tool.typology = typology;
  tool.obj_id = obj_id;
  for (const auto& v : mesh.vertices) tool.bounds.extend(v);
  tool.mesh = std::make_shared<const ttool::TriangleMesh>(std::move(mesh));
  return tool;
}

// A drill-bit-like rod (Ø10, 150 long, canonical frame) and a circular blade (Ø180, 2 thick).
tr::RecipeInputs test_inputs() {
  tr::RecipeInputs inputs;
  inputs.tools.push_back(make_tool("rod_bit_10_150", "twist_drill_bit", tr::make_cylinder(5.0, 150.0, 24), 1));
  ttool::TriangleMesh disc = tr::make_cylinder(90.0, 2.0, 64);
  for (auto& v : disc.vertices) v.z() -= 1.0;
  inputs.tools.push_back(make_tool("disc_blade_180", "circular_saw_blade", std::move(disc), 2));
  return inputs;
}

std::size_t count_of(const std::vector<std::uint8_t>& mask) {
  return static_cast<std::size_t>(std::count(mask.begin(), mask.end(), std::uint8_t{1}));
}

// Every labelled pixel has a depth inside the tool's camera-frame z range, the visible mask lies
// inside the full mask; returns the number of labelled pixels.
std::size_t check_masks_against_depth(const tr::DatasetFrame& frame, const tr::RecipeInputs& inputs) {
  const tr::RenderOutput& out = frame.render;
  EXPECT_EQ(frame.instances.size(), 1u);
  const tr::FrameInstance& instance = frame.instances.front();
  const tr::RecipeTool* tool = nullptr;
  for (const auto& t : inputs.tools) {
    if (t.id == instance.tool_id) tool = &t;
  }
  EXPECT_NE(tool, nullptr);
  double z_min = 1e300;
  double z_max = -1e300;
  for (const auto& v : tool->mesh->vertices) {
    const double z = (instance.camera_from_model * v).z();
    z_min = std::min(z_min, z);
    z_max = std::max(z_max, z);
  }
  const auto visible = out.visible_mask(instance.instance_id);
  const auto& full = out.full_masks.at(instance.instance_id);
  std::size_t labelled = 0;
  std::size_t outside_range = 0;
  std::size_t visible_not_full = 0;
  for (std::size_t i = 0; i < visible.size(); ++i) {
    if (visible[i]) {
      ++labelled;
      if (!(out.depth_z[i] >= z_min - 1e-3 && out.depth_z[i] <= z_max + 1e-3)) ++outside_range;
      if (!full[i]) ++visible_not_full;
    }
    if (out.instance_mask[i] != 0 && out.depth_z[i] <= 0.0f) ++outside_range;
  }
  EXPECT_EQ(outside_range, 0u);
  EXPECT_EQ(visible_not_full, 0u);
  return labelled;
}

double mask_centroid_y(const std::vector<std::uint8_t>& mask, int width) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    if (mask[i]) {
      sum += static_cast<double>(i / static_cast<std::size_t>(width));
      ++n;
    }
  }
  return n ? sum / n : -1.0;
}

// A 64 × 88 checker standing in for the printed board (tests render cannot link scale/).
tr::BoardTexture test_board(const std::filesystem::path& dir) {
  tr::RenderOutput page;
  page.width = 64;
  page.height = 88;
  page.rgb.assign(static_cast<std::size_t>(page.width) * page.height * 3, 1.0f);
  for (int y = 0; y < page.height; ++y) {
    for (int x = 0; x < page.width; ++x) {
      const bool black = x >= 4 && y >= 4 && x < 60 && y < 84 && ((x - 4) / 8 + (y - 4) / 8) % 2 == 0;
      for (int c = 0; c < 3; ++c) page.rgb[(static_cast<std::size_t>(y) * page.width + x) * 3 + c] = black ? 0.0f : 1.0f;
    }
  }
  return ttool::test::board_texture(page, dir);
}

}  // namespace

TEST(RecipeRender, ClassifierFrameIsIdenticalForAnyThreadCount) {
  const tr::Recipe recipe = classifier_recipe();
  const tr::RecipeInputs inputs = test_inputs();
  std::vector<tr::DatasetFrame> frames;
  for (const std::size_t threads : {1u, 2u}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    frames.push_back(tr::render_recipe_frame(recipe, inputs, 4));
  }
  EXPECT_EQ(frames[0].rgb8, frames[1].rgb8);
  EXPECT_EQ(frames[0].render.rgb, frames[1].render.rgb);
  EXPECT_EQ(frames[0].render.instance_mask, frames[1].render.instance_mask);
  EXPECT_EQ(frames[0].render.depth_z, frames[1].render.depth_z);
  // Order does not matter either: another image in between changes nothing.
  tr::render_recipe_frame(recipe, inputs, 2);
  EXPECT_EQ(tr::render_recipe_frame(recipe, inputs, 4).rgb8, frames[0].rgb8);
  // And images differ from each other.
  EXPECT_NE(tr::render_recipe_frame(recipe, inputs, 6).rgb8, frames[0].rgb8);
}

TEST(RecipeRender, ClassifierRendersThroughTheCroppedResizedCamera) {
  const tr::Recipe recipe = classifier_recipe();
  const tr::DatasetFrame frame = tr::render_recipe_frame(recipe, test_inputs(), 0);
  EXPECT_EQ(frame.camera, recipe.camera.cropped(280, 0, 720, 720).resized(96, 96));
  EXPECT_EQ(frame.render.width, 96);
  EXPECT_EQ(frame.rgb8.size(), 96u * 96u * 3u);
  EXPECT_EQ(frame.scene_id, 0);
  EXPECT_EQ(frame.image_id, 0);
  EXPECT_EQ(tr::frame_slot(recipe, 7).scene_id, 2);
  EXPECT_EQ(tr::frame_slot(recipe, 7).image_id, 1);
  // Post-augmentation changed the tone-mapped pixels.
  const auto plain = tr::to_srgb8(frame.render, recipe.render.tone);
  double diff = 0.0;
  for (std::size_t i = 0; i < plain.size(); ++i) diff += std::abs(int(plain[i]) - int(frame.rgb8[i]));
  EXPECT_GT(diff / plain.size(), 0.5);
}

// Masks agree with depth for every recipe kind and both tool shapes, and the classifier puts
// the tool head in the lower part of the full 1280 × 720 frame.
TEST(RecipeRender, ClassifierToolInLowerFrameAndMasksAgreeWithDepth) {
  const tr::Recipe recipe = recipe_of(std::string("kind: classifier\nseed: 3\n") + kCamera +
                                      "output: {size: [160, 90]}\nclassifier: {timber_probability: 0}\n");
  const tr::RecipeInputs inputs = test_inputs();
  for (int index = 0; index < 4; ++index) {
    const tr::DatasetFrame frame = tr::render_recipe_frame(recipe, inputs, index);
    const std::size_t labelled = check_masks_against_depth(frame, inputs);
    EXPECT_GT(labelled, 20u) << index;
    const double cy = mask_centroid_y(frame.render.visible_mask(1), 160);
    EXPECT_GT(cy, 0.5 * 90) << "tool " << frame.instances[0].tool_id << " centroid row " << cy;
  }
}

TEST(RecipeRender, CaptureCamerasMatchGroundTruthAndSeeTheTool) {
  const auto dir = ttool::test::scratch_dir("capture");
  const tr::Recipe recipe = recipe_of(std::string("kind: capture\nseed: 5\n") + kCamera +
                                      "output: {size: [128, 72]}\n"
                                      "capture:\n  board: board.yaml\n  rings: [{elevation_deg: 30, views: 3}, {elevation_deg: 60, views: 2}]\n");
  tr::RecipeInputs inputs = test_inputs();
  inputs.board = test_board(dir);
  const ttool::SparseModel truth = tr::capture_ground_truth(recipe, inputs, 1, 8);  // views 5, 6, 7 of scene 1
  ASSERT_EQ(truth.images.size(), 3u);
  EXPECT_EQ(truth.cameras.at(1), recipe.output_camera());
  for (int index = 5; index < 8; ++index) {
    const tr::DatasetFrame frame = tr::render_recipe_frame(recipe, inputs, index);
    EXPECT_EQ(frame.scene_id, 1);
    const ttool::ColmapImage& image = truth.images.at(frame.image_id + 1);
    EXPECT_EQ(image.name, tr::capture_image_name(frame.image_id));
    const Eigen::Isometry3d difference = image.camera_from_world * frame.world_from_camera;
    EXPECT_LT((difference.matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-9);
    EXPECT_EQ(frame.instances[0].tool_id, "disc_blade_180");  // scene 1 shows the second tool
    EXPECT_GT(check_masks_against_depth(frame, inputs), 20u);
    // The camera looks down at the board: the board centre is in front and in the image.
    const Eigen::Vector3d centre_cam = image.camera_from_world * Eigen::Vector3d(87.5, 125.0, 0.0);
    const auto pixel = frame.camera.project(centre_cam);
    ASSERT_TRUE(pixel.has_value());
    EXPECT_TRUE(frame.camera.contains(*pixel));
    // The camera is above the board (board z points into the table).
    EXPECT_LT(frame.world_from_camera.translation().z(), -100.0);
    // No post-augmentation for photo sets: the written pixels are the tone-mapped render.
    EXPECT_EQ(frame.rgb8, tr::to_srgb8(frame.render, recipe.render.tone));
  }
}

TEST(RecipeRender, SequenceDrillsIntoTimberUpToFullOcclusion) {
  const tr::Recipe recipe = recipe_of(std::string("kind: sequence\nseed: 2\n") + kCamera +
                                      "output: {size: [128, 72]}\n"
                                      "sequence: {frames: 6, drilling_share: 0.4, penetration: [1.5, 1.5], clutter_boxes: 1}\n");
  const tr::RecipeInputs inputs = test_inputs();
  std::vector<std::size_t> visible;
  std::vector<std::size_t> full;
  for (int index = 0; index < 6; ++index) {
    const tr::DatasetFrame frame = tr::render_recipe_frame(recipe, inputs, index);
    EXPECT_EQ(frame.scene_id, 0);
    EXPECT_EQ(frame.instances[0].tool_id, "rod_bit_10_150");
    check_masks_against_depth(frame, inputs);
    visible.push_back(count_of(frame.render.visible_mask(1)));
    full.push_back(count_of(frame.render.full_masks.at(1)));
  }
  EXPECT_GT(visible.front(), 50u);
  EXPECT_GT(full.back(), 50u);  // the tool is still in the view, inside the wood
  EXPECT_EQ(visible.back(), 0u) << "fully occluded at the end";
  EXPECT_LT(visible[4], visible[3]);
}

// The shake while drilling is drilling_vibration_factor × the approach's; the approach itself
// does not depend on it.
TEST(RecipeRender, SequenceShakesByTheDrillingFactorOnlyWhileDrilling) {
  auto pose = [](double factor, int index) {
    const tr::Recipe recipe = recipe_of(std::string("kind: sequence\nseed: 2\n") + kCamera +
                                        "output: {size: [128, 72]}\n"
                                        "sequence: {frames: 10, drilling_share: 0.4, vibration_mm: 1, vibration_deg: 0.5, "
                                        "drilling_vibration_factor: " + std::to_string(factor) + "}\n");
    return tr::recipe_detail::sample_sequence_frame(recipe, test_inputs(), tr::frame_slot(recipe, index)).instances.at(0).camera_from_model;
  };
  // Frame 2 approaches, frame 8 drills; factor 0 gives the unshaken pose while drilling.
  EXPECT_TRUE(pose(1.0, 2).isApprox(pose(3.0, 2), 1e-12)) << "the approach changed with the drilling factor";
  const Eigen::Isometry3d still = pose(0.0, 8);
  const double shake1 = (pose(1.0, 8).translation() - still.translation()).norm();
  const double shake3 = (pose(3.0, 8).translation() - still.translation()).norm();
  EXPECT_GT(shake1, 0.05);
  EXPECT_NEAR(shake3 / shake1, 3.0, 0.05);
  EXPECT_THROW(recipe_of(std::string("kind: sequence\n") + kCamera + "sequence: {drilling_vibration_factor: 11}\n"),
               std::exception);
}

TEST(RecipeRender, SplitIsPerSceneAndToolsTakeTurns) {
  const tr::Recipe recipe = classifier_recipe("split: {validation_fraction: 0.5}\n");
  const tr::RecipeInputs inputs = test_inputs();
  int validation = 0;
  for (int scene = 0; scene < 200; ++scene) validation += tr::scene_is_validation(recipe, scene) ? 1 : 0;
  EXPECT_GT(validation, 70);
  EXPECT_LT(validation, 130);
  EXPECT_EQ(tr::tool_for_frame(recipe, inputs, tr::frame_slot(recipe, 0)).id, "rod_bit_10_150");
  EXPECT_EQ(tr::tool_for_frame(recipe, inputs, tr::frame_slot(recipe, 1)).id, "disc_blade_180");
}
