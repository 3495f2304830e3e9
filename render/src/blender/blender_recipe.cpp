// Recipe frames through Blender: the sampling and the finishing of render_recipe_frame
// (recipe_frame.cpp) around a Cycles render instead of ours.
#include "ttool/render/blender_recipe.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "../recipe/recipe_internal.hpp"
#include "ttool/core/error.hpp"
#include "ttool/render/blender_backend.hpp"
#include "ttool/render/image_output.hpp"

namespace ttool::render {
namespace {

// What render_recipe_frame renders for image `index`, before the render itself.
struct PendingFrame {
  int index = 0;
  FrameSlot slot;
  std::vector<FrameInstance> instances;
  BlenderRenderRequest request;
};

PendingFrame sample_frame(const Recipe& recipe, const RecipeInputs& inputs, int index) {
  if (index < 0) throw Error(fmt::format("image index {} of the recipe {} is negative.", index, recipe.file.string()));
  PendingFrame pending;
  pending.index = index;
  pending.slot = frame_slot(recipe, index);
  recipe_detail::SampledFrame sampled = recipe_detail::sample_frame(recipe, inputs, pending.slot);
  pending.instances = std::move(sampled.instances);
  BlenderRenderRequest& request = pending.request;
  request.name = fmt::format("img{:08d}", index);
  request.scene = std::move(sampled.scene);
  request.camera = recipe.output_camera();
  request.seed = recipe_image_seed(recipe.seed, static_cast<std::uint64_t>(index));
  request.options.samples_per_pixel = recipe.render.samples_per_pixel;
  request.options.max_bounces = recipe.render.max_bounces;
  request.options.max_indirect_luminance = recipe.render.max_indirect_luminance;
  request.options.full_object_masks = true;
  return pending;
}

DatasetFrame finish_frame(const Recipe& recipe, PendingFrame& pending, RenderOutput&& render) {
  const Camera camera = recipe.output_camera();
  DatasetFrame frame{pending.slot.scene_id, pending.slot.image_id, scene_is_validation(recipe, pending.slot.scene_id),
                     camera, pending.request.scene.world_from_camera, std::move(pending.instances), std::move(render),
                     {}};
  frame.rgb8 = recipe_detail::finish_rgb8(recipe, frame.render, camera, pending.request.seed);
  return frame;
}

}  // namespace

void render_recipe_frames_blender(const Recipe& recipe, const RecipeInputs& inputs, const std::vector<int>& indices,
                                  const BlenderRecipeOptions& options,
                                  const std::function<void(const DatasetFrame&)>& on_frame) {
  if (options.frames_per_process < 1) {
    throw Error("BlenderRecipeOptions::frames_per_process must be at least 1; batch one image or more per process.");
  }
  std::size_t done = 0;
  for (std::size_t begin = 0; begin < indices.size(); begin += static_cast<std::size_t>(options.frames_per_process)) {
    const std::size_t end = std::min(indices.size(), begin + static_cast<std::size_t>(options.frames_per_process));
    std::vector<PendingFrame> pending;
    std::vector<BlenderRenderRequest> requests;
    for (std::size_t i = begin; i < end; ++i) {
      pending.push_back(sample_frame(recipe, inputs, indices[i]));
      requests.push_back(pending.back().request);
    }
    BlenderBatchOptions batch;
    batch.work_dir = options.work_dir / fmt::format("batch{:08d}", indices[begin]);
    batch.threads = options.threads;
    batch.keep_work_dir = options.keep_work_dir;
    const BlenderBatchResult result = render_with_blender_until_failure(
        requests, batch, [&](std::size_t i, RenderOutput&& output) {
          on_frame(finish_frame(recipe, pending[i], std::move(output)));
          ++done;
        });
    if (!result.failure.empty()) {
      const PendingFrame& failed = pending[std::min(result.finished, pending.size() - 1)];
      throw Error(fmt::format("Blender stopped at image {} (scene {}, image {}) of the recipe {}; the {} images finished "
                              "before it are written, --resume renders the rest, and {} says why.",
                              failed.index, failed.slot.scene_id, failed.slot.image_id, recipe.file.string(), done,
                              result.log.string()));
    }
  }
}

}  // namespace ttool::render
