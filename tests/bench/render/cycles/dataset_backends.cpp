#include "dataset_backends.hpp"

#include <array>
#include <chrono>
#include <cstdio>
#include <thread>
#include <tuple>

#include "image_error.hpp"
#include "ttool/core/error.hpp"
#include "ttool/core/library.hpp"
#include "ttool/render/blender_recipe.hpp"
#include "ttool/render/image_output.hpp"
#include "ttool/render/recipe.hpp"
#include "ttool/render/recipe_frame.hpp"

namespace tr = ttool::render;

namespace ttool::bench {
namespace {

struct BackendRun {
  std::vector<tr::DatasetFrame> frames;
  double seconds = 0.0;
};

BackendRun run_embree(const tr::Recipe& recipe, const tr::RecipeInputs& inputs) {
  BackendRun run;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < recipe.count; ++i) run.frames.push_back(tr::render_recipe_frame(recipe, inputs, i));
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

BackendRun run_blender(const tr::Recipe& recipe, const tr::RecipeInputs& inputs, const DatasetBenchOptions& o,
                       const std::string& name) {
  BackendRun run;
  std::vector<int> indices;
  for (int i = 0; i < recipe.count; ++i) indices.push_back(i);
  tr::BlenderRecipeOptions options;
  options.work_dir = o.out_dir / ("blender_" + name);
  options.frames_per_process = o.blender_batch;
  const auto start = std::chrono::steady_clock::now();
  tr::render_recipe_frames_blender(recipe, inputs, indices, options,
                                   [&](const tr::DatasetFrame& frame) { run.frames.push_back(frame); });
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

double mean_rmse(const BackendRun& run, const BackendRun& reference) {
  double sum = 0.0;
  for (std::size_t i = 0; i < run.frames.size(); ++i) sum += rmse(run.frames[i].render.rgb, reference.frames[i].render.rgb);
  return sum / run.frames.size();
}

// Embree on the left, Blender on the right, 8 px apart, the recipe's tone mapping (without the
// classifier's post-augmentation, which is identical on both sides).
void write_side_by_side(const std::filesystem::path& path, const tr::RenderOutput& left, const tr::RenderOutput& right,
                        const tr::ToneMapping& tone) {
  const int gap = 8;
  tr::RenderOutput out;
  out.width = 2 * left.width + gap;
  out.height = left.height;
  out.rgb.assign(static_cast<std::size_t>(out.width) * out.height * 3, 1.0f);
  for (int y = 0; y < left.height; ++y) {
    for (int x = 0; x < left.width; ++x) {
      for (int c = 0; c < 3; ++c) {
        const std::size_t src = (static_cast<std::size_t>(y) * left.width + x) * 3 + c;
        out.rgb[(static_cast<std::size_t>(y) * out.width + x) * 3 + c] = left.rgb[src];
        out.rgb[(static_cast<std::size_t>(y) * out.width + x + left.width + gap) * 3 + c] = right.rgb[src];
      }
    }
  }
  tr::write_rgb_image(path, out, tone, 85);
}

}  // namespace

int run_dataset_backends(const DatasetBenchOptions& o) {
  try {
    tr::Recipe recipe = tr::read_recipe(o.recipe);
    recipe.count = o.count;
    recipe.output.size = std::array<int, 2>{o.size, o.size};
    if (!o.tool.empty()) recipe.tools = {o.tool};
    const ToolLibrary library = ToolLibrary::open(o.library);
    tr::RecipeInputs inputs;
    inputs.tools = tr::load_recipe_tools(recipe, library);
    if (recipe.kind == tr::RecipeKind::capture) {
      throw Error("the dataset benchmark takes classifier and sequence recipes (capture needs the board texture of "
                  "`ttool render`); pass --dataset-recipe recipes/render/classifier.yaml.");
    }
    std::filesystem::create_directories(o.out_dir);
    const Camera camera = recipe.output_camera();
    std::printf("== dataset backends: %s, %d images of %dx%d (%s camera), %d spp against %d-spp references, %u threads\n",
                recipe.file.string().c_str(), recipe.count, camera.width(), camera.height(),
                std::string(to_string(camera.model())).c_str(), o.spp, o.reference_spp,
                std::thread::hardware_concurrency());
    tr::Recipe reference_recipe = recipe;
    reference_recipe.render.samples_per_pixel = o.reference_spp;
    recipe.render.samples_per_pixel = o.spp;
    const BackendRun embree_reference = run_embree(reference_recipe, inputs);
    const BackendRun embree = run_embree(recipe, inputs);
    const BackendRun blender_reference = run_blender(reference_recipe, inputs, o, "reference");
    const BackendRun blender = run_blender(recipe, inputs, o, "measured");
    std::printf("| backend | images | s | images/s | RMSE vs own %d-spp reference | mean pixel |\n|---|---|---|---|---|---|\n",
                o.reference_spp);
    for (const auto& [name, run, reference] :
         {std::tuple{"embree", &embree, &embree_reference}, std::tuple{"blender", &blender, &blender_reference}}) {
      double mean = 0.0;
      for (const auto& f : reference->frames) mean += mean_value(f.render.rgb);
      std::printf("| %s | %zu | %.1f | %.3f | %.4f | %.4f |\n", name, run->frames.size(), run->seconds,
                  run->frames.size() / run->seconds, mean_rmse(*run, *reference), mean / reference->frames.size());
    }
    std::printf("RMSE between the two references (consistency): %.4f\n", mean_rmse(embree_reference, blender_reference));
    std::printf("reference seconds: embree %.1f, blender %.1f (Blender start-up included, one process per %d images)\n",
                embree_reference.seconds, blender_reference.seconds, o.blender_batch);
    write_side_by_side(o.out_dir / "side_by_side_dataset.jpg", embree_reference.frames.front().render,
                       blender_reference.frames.front().render, recipe.render.tone);
    std::printf("wrote %s (image 0, references: Embree left, Blender right)\n",
                (o.out_dir / "side_by_side_dataset.jpg").string().c_str());
    return 0;
  } catch (const Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

}  // namespace ttool::bench
