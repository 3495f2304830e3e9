#pragma once
// `ttool render --backend blender`: the frames of a recipe sampled by the same C++ code as the
// Embree backend (poses, camera, materials, lights, environment, seeds), rendered by Blender
// Cycles in batches (one Blender process per batch), then finished exactly as ours (tone
// mapping, post-augmentation) into DatasetFrames for the same dataset writers.
#include <filesystem>
#include <functional>
#include <vector>

#include "ttool/render/dataset_frame.hpp"
#include "ttool/render/recipe.hpp"
#include "ttool/render/recipe_frame.hpp"

namespace ttool::render {

struct BlenderRecipeOptions {
  std::filesystem::path work_dir;  // scratch for the batches' jobs and EXRs (e.g. OUT/.blender)
  int threads = 0;                 // Cycles CPU threads; 0: all cores
  int frames_per_process = 16;     // images per Blender process: its ~2 s start-up is paid once per batch
  bool keep_work_dir = false;
};

// Renders the recipe images `indices` (in that order), calling on_frame for each as soon as its
// batch is done. When Blender crashes, every image finished before it is still passed to
// on_frame, then ttool::Error names the image it stopped at and Blender's log.
void render_recipe_frames_blender(const Recipe& recipe, const RecipeInputs& inputs, const std::vector<int>& indices,
                                  const BlenderRecipeOptions& options,
                                  const std::function<void(const DatasetFrame&)>& on_frame);

}  // namespace ttool::render
