// `ttool render`: a synthetic dataset from a scene recipe (docs/datasets.md).
#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <thread>

#include "commands.hpp"
#include "render_capture_files.hpp"
#include "render_recipe_stamp.hpp"
#include "ttool/core/error.hpp"
#include "ttool/core/library.hpp"
#include "ttool/core/progress.hpp"
#include "ttool/mesh/parametric/typology_registry.hpp"
#include "ttool/render/blender_recipe.hpp"
#include "ttool/render/dataset_writer.hpp"
#include "ttool/render/recipe.hpp"
#include "ttool/render/recipe_frame.hpp"

namespace ttool::cli {

namespace {

struct Shard {
  int index = 1;  // 1 … count
  int count = 1;
};

Shard parse_shard(const std::string& text) {
  Shard shard;
  char slash = 0;
  char extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &shard.index, &slash, &shard.count, &extra) != 3 || slash != '/' ||
      shard.count < 1 || shard.index < 1 || shard.index > shard.count) {
    throw Error(fmt::format("--shard '{}' is not i/N with 1 <= i <= N; write e.g. --shard 2/4 for the second of four.", text));
  }
  return shard;
}

// Contiguous blocks: shard i of N renders [⌊(i−1)·count/N⌋, ⌊i·count/N⌋), so shards never overlap
// and together cover every image.
std::pair<int, int> shard_range(const Shard& shard, int count) {
  const auto begin = static_cast<long long>(shard.index - 1) * count / shard.count;
  const auto end = static_cast<long long>(shard.index) * count / shard.count;
  return {static_cast<int>(begin), static_cast<int>(end)};
}

}  // namespace

void register_render(CLI::App& app) {
  CLI::App* command = app.add_subcommand("render", "Render a synthetic dataset from a scene recipe");
  struct Options {
    std::string recipe, library, out, shard = "1/1";
    int count = 0;
    long long seed = -1;
    bool resume = false;
    int threads = 0;
    std::string backend = "embree";
    int blender_batch = 16;
  };
  auto o = std::make_shared<Options>();
  command->add_option("--recipe", o->recipe, "Scene recipe (recipes/render/{classifier,capture,sequence}.yaml)")->required();
  command->add_option("--library", o->library, "Tool library the recipe's tools come from")->required();
  command->add_option("--out", o->out, "Dataset folder (BOP under OUT/bop, ImageFolder, COCO, mosaic.jpg)")->required();
  auto* count = command->add_option("--count", o->count, "Images to render (default: the recipe's count)");
  count->check(CLI::Range(1, 100000000));
  auto* seed = command->add_option("--seed", o->seed, "Recipe seed (default: the recipe's seed)");
  seed->check(CLI::Range(0LL, 2147483647LL));
  command->add_option("--shard", o->shard, "Render only part i of N of the images, e.g. 2/4")->capture_default_str();
  command->add_flag("--resume", o->resume, "Skip images already complete in OUT (after a kill)");
  command->add_option("--threads", o->threads, "Worker threads (default: all cores); the output is the same for any")
      ->check(CLI::Range(1, 1024));
  command->add_option("--backend", o->backend, "Renderer: embree (ours) or blender (Cycles, docs/blender-backend.md)")
      ->check(CLI::IsMember({"embree", "blender"}))
      ->capture_default_str();
  command->add_option("--blender-batch", o->blender_batch, "Images per Blender process (--backend blender)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  command->footer(
      "Examples:\n"
      "  ttool render --recipe recipes/render/classifier.yaml --library lib --out data/cls --count 2000\n"
      "  ttool render --recipe recipes/render/classifier.yaml --library lib --out data/cls --shard 1/4\n"
      "  ttool render --recipe recipes/render/sequence.yaml --library lib --out data/seq --resume\n"
      "  ttool render --recipe recipes/render/capture.yaml --library lib --out data/cap --backend blender\n"
      "Images are a function of (recipe, seed, image index) only: shards into one OUT, a resumed run and\n"
      "any --threads give the same files as one uninterrupted run.");
  on_run(command, [o, count, seed] {
    render::Recipe recipe = render::read_recipe(o->recipe);
    if (count->count() > 0) recipe.count = o->count;
    if (seed->count() > 0) recipe.seed = static_cast<std::uint64_t>(o->seed);
    const Shard shard = parse_shard(o->shard);
    const std::string stamp = recipe_stamp(o->recipe, recipe.seed);
    if (o->resume) check_recipe_stamp(o->out, stamp);
    const int threads = o->threads > 0 ? o->threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));

    const ToolLibrary library = ToolLibrary::open(o->library);
    std::vector<std::string> typologies;
    for (const auto& typology : mesh::typologies()) typologies.push_back(typology.name);
    for (const auto& id : library.ids()) typologies.push_back(library.get(id).typology);
    render::check_fixed_typologies(recipe, typologies);
    render::RecipeInputs inputs;
    inputs.tools = render::load_recipe_tools(recipe, library);
    if (recipe.kind == render::RecipeKind::capture) inputs.board = prepare_capture_board(recipe, o->out);

    render::DatasetInfo info;
    info.out_dir = o->out;
    info.recipe_name = recipe.name;
    for (const auto& tool : inputs.tools) info.tool_ids.push_back(tool.id);
    info.library_root = library.root();
    info.rgb_extension = recipe.output.format == "jpg" ? ".jpg" : ".png";
    info.jpeg_quality = recipe.output.jpeg_quality;
    info.write_bop = recipe.writers.bop;
    info.write_classify = recipe.writers.classify;
    info.write_coco = recipe.writers.coco;
    info.camera = recipe.output_camera();
    write_recipe_stamp(o->out, stamp);
    const render::DatasetWriter writer(info);

    const auto [begin, end] = shard_range(shard, recipe.count);
    std::vector<int> shard_indices;
    std::vector<int> todo;
    for (int index = begin; index < end; ++index) {
      shard_indices.push_back(index);
      const render::FrameSlot slot = render::frame_slot(recipe, index);
      if (!o->resume || !writer.has_frame(slot.scene_id, slot.image_id)) todo.push_back(index);
    }
    std::fprintf(stderr, "%s: %d images (%d–%d of %d, shard %d/%d), %zu to render, %d threads, %dx%d, %d spp, %s\n",
                 recipe.name.c_str(), end - begin, begin, end - 1, recipe.count, shard.index, shard.count, todo.size(),
                 threads, recipe.output_camera().width(), recipe.output_camera().height(), recipe.render.samples_per_pixel,
                 o->backend.c_str());
    const auto start = std::chrono::steady_clock::now();
    {
      ProgressBar progress("render " + recipe.name, todo.size(), "img");
      const auto write = [&](const render::DatasetFrame& frame) {
        // The photo first: the writer's record comes last, so a complete record means a complete frame.
        if (recipe.kind == render::RecipeKind::capture) write_capture_photo(recipe, frame, o->out);
        writer.write_frame(frame);
        progress.advance();
      };
      if (o->backend == "blender") {
        render::BlenderRecipeOptions blender;
        // Per shard, so that shards rendering into one OUT at once keep apart.
        blender.work_dir = std::filesystem::path(o->out) / fmt::format(".blender_work_{}_of_{}", shard.index, shard.count);
        blender.threads = threads;
        blender.frames_per_process = o->blender_batch;
        render::render_recipe_frames_blender(recipe, inputs, todo, blender, write);
        std::filesystem::remove_all(blender.work_dir);
      } else {
        tbb::parallel_for(std::size_t{0}, todo.size(),
                          [&](std::size_t i) { write(render::render_recipe_frame(recipe, inputs, todo[i])); });
      }
      progress.finish();
    }
    if (recipe.kind == render::RecipeKind::capture) write_capture_ground_truth(recipe, inputs, shard_indices, o->out);
    writer.finalize();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("rendered %zu images in %.1f s (%.2f images/s) into %s\n", todo.size(), seconds,
                seconds > 0.0 ? todo.size() / seconds : 0.0, o->out.c_str());
    return 0;
  });
}

}  // namespace ttool::cli
