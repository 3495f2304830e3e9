// `--backend blender` against our Embree renderer: the same recipe and seed give masks with
// IoU >= 0.99 per image (pinhole and radial–tangential cameras), byte-identical BOP ground
// truth, and on a plain diffuse scene a small mean colour difference after tone mapping. Needs
// Blender (skipped with a message without it). 3 images of 160 px, 4 spp keep it short.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "../core/test_library_fixtures.hpp"
#include "test_data.hpp"
#include "ttool/core/library.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"
#include "ttool/render/blender_backend.hpp"
#include "ttool/render/blender_export.hpp"
#include "ttool/render/blender_recipe.hpp"
#include "ttool/render/dataset_writer.hpp"
#include "ttool/render/image_output.hpp"
#include "ttool/render/recipe.hpp"
#include "ttool/render/recipe_frame.hpp"
#include "ttool/render/shapes.hpp"

namespace tr = ttool::render;

namespace {

// Pure Lambert (no specular coat): exported as Blender's Diffuse BSDF, the same BSDF exactly.
tr::Diffuse lambert(const tr::Rgb& albedo) {
  tr::Diffuse d;
  d.albedo = albedo;
  d.specular = 0.0f;
  return d;
}

bool blender_available() {
  try {
    tr::find_blender();
    return true;
  } catch (const ttool::Error&) {
    return false;
  }
}

#define BLENDER_OR_SKIP() \
  if (!blender_available()) GTEST_SKIP() << "Blender not found: install it (apt-get install blender) or set TTOOL_BLENDER"

// TTool's onboard camera, pinhole or with its radial–tangential lens, centre square at 160 px.
tr::Recipe classifier_recipe(bool distorted) {
  const std::string camera =
      std::string("camera:\n  inline: {model: ") + (distorted ? "radtan" : "pinhole") +
      ", width: 1280, height: 720, fx: 561.797, fy: 561.460, cx: 643.494, cy: 344.306" +
      (distorted ? ",\n           distortion: [-0.247763, 0.0745897, 0.000200104, 0.000234762, -0.0105101]}\n" : "}\n");
  const std::string text = "kind: classifier\nname: blender_test\nseed: 11\ncount: 3\n" + camera +
                           "output: {crop: [280, 0, 720, 720], size: [160, 160]}\n"
                           "render: {samples_per_pixel: 4, max_bounces: 3}\n"
                           "classifier: {images_per_scene: 3}\n"
                           "writers: {bop: true, classify: false, coco: false}\n";
  return tr::parse_recipe(text, ttool::test::source_dir() / "recipes" / "render" / "blender_test.yaml");
}

tr::RecipeInputs rod_inputs() {
  tr::RecipeTool tool;
  tool.id = "rod_bit_10_150";
  tool.typology = "twist_drill_bit";
  tool.obj_id = 1;
  ttool::TriangleMesh mesh = ttool::test::cylinder_mesh(5.0, 150.0, 32, 2);
  for (const auto& v : mesh.vertices) tool.bounds.extend(v);
  tool.mesh = std::make_shared<const ttool::TriangleMesh>(std::move(mesh));
  tr::RecipeInputs inputs;
  inputs.tools.push_back(tool);
  return inputs;
}

double iou(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  std::size_t both = 0, either = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    both += a[i] && b[i];
    either += a[i] || b[i];
  }
  return either == 0 ? 1.0 : static_cast<double>(both) / either;
}

struct BackendFrames {
  std::vector<tr::DatasetFrame> embree;
  std::vector<tr::DatasetFrame> blender;
};

// Both backends' frames of one recipe, rendered once per test run.
const BackendFrames& frames_of(bool distorted) {
  static std::map<bool, BackendFrames> cache;
  auto it = cache.find(distorted);
  if (it != cache.end()) return it->second;
  const tr::Recipe recipe = classifier_recipe(distorted);
  const tr::RecipeInputs inputs = rod_inputs();
  BackendFrames frames;
  std::vector<int> indices;
  for (int i = 0; i < recipe.count; ++i) {
    indices.push_back(i);
    frames.embree.push_back(tr::render_recipe_frame(recipe, inputs, i));
  }
  tr::BlenderRecipeOptions options;
  options.work_dir = ttool::test::scratch_dir(distorted ? "blender_radtan" : "blender_pinhole");
  options.threads = 2;
  tr::render_recipe_frames_blender(recipe, inputs, indices, options,
                                   [&](const tr::DatasetFrame& f) { frames.blender.push_back(f); });
  return cache.emplace(distorted, std::move(frames)).first->second;
}

void expect_masks_match(bool distorted) {
  const BackendFrames& frames = frames_of(distorted);
  ASSERT_EQ(frames.blender.size(), frames.embree.size());
  for (std::size_t i = 0; i < frames.embree.size(); ++i) {
    const tr::RenderOutput& ours = frames.embree[i].render;
    const tr::RenderOutput& cycles = frames.blender[i].render;
    ASSERT_EQ(cycles.width, ours.width);
    ASSERT_EQ(cycles.height, ours.height);
    const auto visible_ours = ours.visible_mask(1);
    const auto visible_cycles = cycles.visible_mask(1);
    const std::size_t area = static_cast<std::size_t>(std::count(visible_ours.begin(), visible_ours.end(), 1));
    const double visible_iou = iou(visible_ours, visible_cycles);
    const double full_iou = iou(ours.full_masks.at(1), cycles.full_masks.at(1));
    const double valid_iou = iou(ours.valid, cycles.valid);
    std::cout << (distorted ? "radtan" : "pinhole") << " image " << i << ": tool " << area
              << " px, IoU visible " << visible_iou << ", full " << full_iou << ", valid field " << valid_iou << "\n";
    EXPECT_GT(area, 500u) << "the tool should fill a good part of the image";
    EXPECT_GE(visible_iou, 0.99);
    EXPECT_GE(full_iou, 0.99);
    EXPECT_EQ(valid_iou, 1.0);
    // Depth where both see the tool: same surface, so well under a millimetre apart.
    double worst = 0.0;
    for (std::size_t p = 0; p < visible_ours.size(); ++p) {
      if (visible_ours[p] && visible_cycles[p]) worst = std::max(worst, double(std::abs(ours.depth_z[p] - cycles.depth_z[p])));
    }
    std::cout << "  worst tool depth difference " << worst << " mm\n";
    EXPECT_LT(worst, 2.0);
  }
}

std::string file_text(const std::filesystem::path& path) { return ttool::read_file(path); }

}  // namespace

TEST(BlenderBackend, MasksMatchEmbreePinhole) {
  BLENDER_OR_SKIP();
  expect_masks_match(false);
}

TEST(BlenderBackend, MasksMatchEmbreeRadialTangential) {
  BLENDER_OR_SKIP();
  expect_masks_match(true);
}

TEST(BlenderBackend, BopGroundTruthIsIdentical) {
  BLENDER_OR_SKIP();
  const tr::Recipe recipe = classifier_recipe(true);
  const BackendFrames& frames = frames_of(true);
  const auto library_dir = ttool::test::scratch_dir("blender_bop_library");
  {
    ttool::ToolLibrary library = ttool::ToolLibrary::create_or_open(library_dir);
    const tr::RecipeInputs inputs = rod_inputs();
    const ttool::TriangleMesh& rod = *inputs.tools.front().mesh;
    library.add(ttool::test::drill_entry("rod_bit_10_150", rod, 10.0, 150.0), rod);
  }
  std::map<std::string, std::filesystem::path> dirs;
  for (const std::string backend : {"embree", "blender"}) {
    tr::DatasetInfo info;
    info.out_dir = ttool::test::scratch_dir("blender_bop_" + backend);
    info.recipe_name = recipe.name;
    info.tool_ids = {"rod_bit_10_150"};
    info.library_root = library_dir;
    info.write_bop = true;
    info.write_classify = false;
    info.write_coco = false;
    info.camera = recipe.output_camera();
    const tr::DatasetWriter writer(info);
    for (const auto& frame : backend == "embree" ? frames.embree : frames.blender) writer.write_frame(frame);
    writer.finalize();
    dirs[backend] = info.out_dir / "bop";
  }
  int compared = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dirs["embree"])) {
    const std::string name = entry.path().filename().string();
    if (name != "scene_gt.json" && name != "scene_camera.json" && name != "camera.json") continue;
    const auto other = dirs["blender"] / entry.path().lexically_relative(dirs["embree"]);
    ASSERT_TRUE(std::filesystem::exists(other)) << other;
    EXPECT_EQ(file_text(entry.path()), file_text(other)) << name << " differs between the backends";
    ++compared;
  }
  EXPECT_GE(compared, 3);  // camera.json and, per scene, scene_gt.json and scene_camera.json
}

// A grey Lambertian sphere under a constant white sky: both renderers compute the same integral,
// so after the filmic tone curve they may differ only by noise and Cycles' sampling.
TEST(BlenderBackend, DiffuseSceneColourMatches) {
  BLENDER_OR_SKIP();
  tr::Scene scene;
  auto sky = std::make_shared<tr::Image>(8, 4);
  std::fill(sky->rgb.begin(), sky->rgb.end(), 0.8f);
  scene.environment.image = sky;
  tr::SceneObject sphere;
  sphere.mesh = std::make_shared<const ttool::TriangleMesh>(tr::make_sphere(40.0, 96, 48));
  sphere.world_from_model = Eigen::Translation3d(0.0, 0.0, 300.0);
  sphere.material = lambert(tr::Rgb(0.6f, 0.45f, 0.3f));
  sphere.normals = tr::ShadingNormals::smooth;
  sphere.instance_id = 1;
  scene.objects.push_back(sphere);
  const ttool::Camera camera = ttool::Camera::pinhole(160, 120, 200.0, 200.0, 79.5, 59.5);
  tr::RenderOptions options;
  options.samples_per_pixel = 64;
  options.max_bounces = 4;
  options.max_indirect_luminance = 0.0f;
  const tr::RenderOutput ours = tr::render_image(scene, camera, 5, options);
  tr::BlenderRenderRequest request;
  request.name = "diffuse";
  request.scene = scene;
  request.camera = camera;
  request.seed = 5;
  request.options = options;
  tr::BlenderBatchOptions batch;
  batch.work_dir = ttool::test::scratch_dir("blender_diffuse");
  batch.threads = 2;
  tr::RenderOutput cycles;
  tr::render_with_blender({request}, batch, [&](std::size_t, tr::RenderOutput&& out) { cycles = std::move(out); });
  const auto a = tr::to_srgb8(ours);
  const auto b = tr::to_srgb8(cycles);
  ASSERT_EQ(a.size(), b.size());
  const auto mask = ours.visible_mask(1);
  double object_sum[3] = {0, 0, 0};
  double total = 0.0;
  std::size_t object_pixels = 0;
  for (std::size_t p = 0; p < mask.size(); ++p) {
    for (int c = 0; c < 3; ++c) {
      const double d = double(b[3 * p + c]) - double(a[3 * p + c]);
      total += std::abs(d);
      if (mask[p]) object_sum[c] += d;
    }
    object_pixels += mask[p];
  }
  const double mean_abs = total / a.size();
  // A convex Lambertian surface under a uniform sky reflects albedo × sky radiance at every point.
  double linear_ours = 0.0, linear_cycles = 0.0;
  for (std::size_t p = 0; p < mask.size(); ++p) {
    if (mask[p]) {
      linear_ours += ours.rgb[3 * p];
      linear_cycles += cycles.rgb[3 * p];
    }
  }
  std::cout << "diffuse sphere red, linear: exact " << 0.6 * 0.8 << ", ours " << linear_ours / object_pixels
            << ", Cycles " << linear_cycles / object_pixels << "\n";
  std::cout << "diffuse sphere: mean |difference| " << mean_abs << " levels over all pixels; mean signed difference "
            << "on the sphere (Cycles − ours) R " << object_sum[0] / object_pixels << " G "
            << object_sum[1] / object_pixels << " B " << object_sum[2] / object_pixels << " levels\n";
  // Measured: 0.08 levels over the image, |0.02–0.04| on the sphere. The per-pixel noise at 64 spp
  // (~2 levels) averages to ~0.03 over the sphere's ~8000 pixels, so 0.5 levels is > 10 σ and
  // still catches a 0.5 % bias in either renderer (a Principled coat instead of Lambert is +10 %).
  EXPECT_LT(mean_abs, 0.5);
  for (int c = 0; c < 3; ++c) EXPECT_LT(std::abs(object_sum[c] / object_pixels), 0.5);
  EXPECT_NEAR(linear_cycles / object_pixels, 0.48, 0.01);
}

// Same scene, seed and options: the same pixels, so a Blender dataset is reproducible too.
TEST(BlenderBackend, SameSeedGivesIdenticalImages) {
  BLENDER_OR_SKIP();
  tr::Scene scene;
  tr::SceneObject sphere;
  sphere.mesh = std::make_shared<const ttool::TriangleMesh>(tr::make_sphere(40.0, 48, 24));
  sphere.world_from_model = Eigen::Translation3d(0.0, 0.0, 300.0);
  sphere.instance_id = 1;
  scene.objects.push_back(sphere);  // default diffuse with its coat, under the procedural workshop
  tr::BlenderRenderRequest request;
  request.name = "repeat";
  request.scene = scene;
  request.camera = ttool::Camera::pinhole(64, 48, 80.0, 80.0, 31.5, 23.5);
  request.seed = 9;
  request.options.samples_per_pixel = 8;
  request.options.full_object_masks = true;
  std::vector<tr::RenderOutput> runs;
  for (int run = 0; run < 2; ++run) {
    tr::BlenderBatchOptions batch;
    batch.work_dir = ttool::test::scratch_dir("blender_repeat_" + std::to_string(run));
    batch.threads = 2;
    tr::BlenderRenderRequest again = request;
    again.name = "repeat_again";
    tr::render_with_blender({request, again}, batch, [&](std::size_t, tr::RenderOutput&& out) { runs.push_back(out); });
  }
  ASSERT_EQ(runs.size(), 4u);
  std::size_t differing = 0;
  for (std::size_t i = 0; i < runs[0].rgb.size(); ++i) differing += runs[0].rgb[i] != runs[2].rgb[i];
  std::cout << "repeat: " << differing << " of " << runs[0].rgb.size() << " values differ between processes\n";
  EXPECT_EQ(differing, 0u);
  EXPECT_EQ(runs[0].rgb, runs[1].rgb) << "the same request twice in one process";
  EXPECT_EQ(runs[0].instance_mask, runs[2].instance_mask);
  EXPECT_EQ(runs[0].full_masks, runs[2].full_masks);
}
