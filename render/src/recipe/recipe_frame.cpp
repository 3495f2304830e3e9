// From an image index to a finished DatasetFrame, and the bookkeeping around it.
#include "ttool/render/recipe_frame.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <memory>
#include <mutex>

#include "recipe_internal.hpp"
#include "ttool/core/error.hpp"
#include "ttool/core/library.hpp"
#include "ttool/core/mesh_io.hpp"
#include "ttool/render/image_output.hpp"
#include "ttool/render/prepared_scene.hpp"
#include "ttool/render/ray_table.hpp"
#include "ttool/render/render.hpp"

namespace ttool::render {

bool RecipeTool::is_disc() const {
  const Eigen::Vector3d extent = bounds.sizes();
  return extent.z() < 0.5 * std::max(extent.x(), extent.y());
}

void check_fixed_typologies(const Recipe& recipe, std::vector<std::string> known) {
  const ToolMount& mount = recipe.kind == RecipeKind::sequence ? recipe.sequence.mount : recipe.classifier.mount;
  std::sort(known.begin(), known.end());
  known.erase(std::unique(known.begin(), known.end()), known.end());
  for (const std::string& typology : mount.fixed_typologies) {
    if (!std::binary_search(known.begin(), known.end(), typology)) {
      throw Error(fmt::format("the recipe {} lists '{}' in mount.fixed_typologies, which is no known typology; fix the "
                              "spelling (known: {}).",
                              recipe.file.string(), typology, fmt::join(known, ", ")));
    }
  }
}

std::vector<RecipeTool> load_recipe_tools(const Recipe& recipe, const ToolLibrary& library) {
  std::vector<std::string> ids = recipe.tools.empty() ? library.ids() : recipe.tools;
  if (ids.empty()) {
    throw Error(fmt::format("the library {} holds no tools for the recipe {}; add some with `ttool library add-toolset`.",
                            library.root().string(), recipe.file.string()));
  }
  std::vector<RecipeTool> tools;
  for (const std::string& id : ids) {
    if (!library.contains(id)) {
      throw Error(fmt::format("the recipe {} names the tool '{}', which the library {} lacks; see `ttool library list`.",
                              recipe.file.string(), id, library.root().string()));
    }
    const ToolEntry entry = library.get(id);
    TriangleMesh mesh = read_mesh(library.model_path(id));
    if (const auto brush = library.brush_path(id)) read_brush(*brush, mesh);
    RecipeTool tool;
    tool.id = id;
    tool.typology = entry.typology;
    tool.obj_id = static_cast<int>(tools.size()) + 1;
    for (const auto& v : mesh.vertices) tool.bounds.extend(v);
    tool.mesh = std::make_shared<const TriangleMesh>(std::move(mesh));
    tools.push_back(std::move(tool));
  }
  return tools;
}

FrameSlot frame_slot(const Recipe& recipe, int index) {
  const int per_scene = recipe.images_per_scene();
  return {index, index / per_scene, index % per_scene};
}

bool scene_is_validation(const Recipe& recipe, int scene_id) {
  RecipeRandom rng(recipe_scene_seed(recipe.seed, static_cast<std::uint64_t>(scene_id)), "split");
  return rng.uniform() < recipe.split.validation_fraction;
}

const RecipeTool& tool_for_frame(const Recipe& recipe, const RecipeInputs& inputs, const FrameSlot& slot) {
  if (inputs.tools.empty()) throw Error(fmt::format("the recipe {} has no tools to render; give a library with tools.", recipe.file.string()));
  const int key = recipe.kind == RecipeKind::classifier ? slot.index : slot.scene_id;
  return inputs.tools[static_cast<std::size_t>(key) % inputs.tools.size()];
}

namespace {

// Every image of a run shares one camera; its ray table is built once per process.
std::shared_ptr<const RayTable> ray_table_for(const Camera& camera) {
  static std::mutex mutex;
  static std::vector<std::shared_ptr<const RayTable>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  for (const auto& table : cache) {
    if (table->camera() == camera) return table;
  }
  cache.push_back(std::make_shared<const RayTable>(camera));
  if (cache.size() > 8) cache.erase(cache.begin());
  return cache.back();
}

}  // namespace

namespace recipe_detail {

SampledFrame sample_frame(const Recipe& recipe, const RecipeInputs& inputs, const FrameSlot& slot) {
  switch (recipe.kind) {
    case RecipeKind::classifier: return sample_classifier_frame(recipe, inputs, slot);
    case RecipeKind::capture: return sample_capture_frame(recipe, inputs, slot);
    case RecipeKind::sequence: return sample_sequence_frame(recipe, inputs, slot);
  }
  throw Error(fmt::format("the recipe {} has an unknown kind.", recipe.file.string()));
}

std::vector<std::uint8_t> finish_rgb8(const Recipe& recipe, const RenderOutput& render, const Camera& camera,
                                      std::uint64_t image_seed) {
  std::vector<std::uint8_t> rgb8 = to_srgb8(render, recipe.render.tone);
  if (recipe.kind != RecipeKind::classifier) return rgb8;
  RecipeRandom rng(image_seed, "augment");
  return post_augment(rgb8, camera.width(), camera.height(), recipe.classifier.augment, rng);
}

}  // namespace recipe_detail

DatasetFrame render_recipe_frame(const Recipe& recipe, const RecipeInputs& inputs, int index) {
  if (index < 0) throw Error(fmt::format("image index {} of the recipe {} is negative.", index, recipe.file.string()));
  const FrameSlot slot = frame_slot(recipe, index);
  recipe_detail::SampledFrame sampled = recipe_detail::sample_frame(recipe, inputs, slot);
  const Camera camera = recipe.output_camera();
  const auto rays = ray_table_for(camera);
  const PreparedScene prepared(sampled.scene);
  RenderOptions options;
  options.samples_per_pixel = recipe.render.samples_per_pixel;
  options.max_bounces = recipe.render.max_bounces;
  options.max_indirect_luminance = recipe.render.max_indirect_luminance;
  options.full_object_masks = true;
  const std::uint64_t seed = recipe_image_seed(recipe.seed, static_cast<std::uint64_t>(index));

  // Camera has no default, so the frame starts from its leading fields.
  DatasetFrame frame{slot.scene_id, slot.image_id, scene_is_validation(recipe, slot.scene_id), camera,
                     sampled.scene.world_from_camera, std::move(sampled.instances), RenderOutput{}, {}};
  frame.render = render_image(prepared, *rays, sampled.scene.world_from_camera, seed, options);
  frame.rgb8 = recipe_detail::finish_rgb8(recipe, frame.render, camera, seed);
  return frame;
}

SparseModel capture_ground_truth(const Recipe& recipe, const RecipeInputs& inputs, int scene_id, int count) {
  SparseModel model;
  model.cameras.emplace(1, recipe.output_camera());
  const int per_scene = recipe.images_per_scene();
  for (int image_id = 0; image_id < per_scene && scene_id * per_scene + image_id < count; ++image_id) {
    ColmapImage image;
    image.image_id = image_id + 1;
    image.camera_id = 1;
    image.name = capture_image_name(image_id);
    image.camera_from_world = capture_world_from_camera(recipe, inputs, scene_id, image_id).inverse();
    model.images.emplace(image.image_id, image);
  }
  return model;
}

std::string capture_image_name(int image_id) { return fmt::format("{:06d}.jpg", image_id); }

std::filesystem::path capture_scene_dir(const std::filesystem::path& out_dir, int scene_id) {
  return out_dir / "capture" / fmt::format("{:06d}", scene_id);
}

}  // namespace ttool::render
