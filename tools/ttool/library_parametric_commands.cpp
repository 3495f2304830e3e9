// `ttool library add-parametric|add-toolset|preview`: catalogue tools generated from their id and a
// toolset recipe (docs/catalogue.md), and a picture of any library model for a person to check.
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <cstdio>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "ttool/core/error.hpp"
#include "ttool/core/library.hpp"
#include "ttool/core/mesh_io.hpp"
#include "ttool/core/progress.hpp"
#include "ttool/mesh/mesh_qa.hpp"
#include "ttool/mesh/parametric/parametric_tool.hpp"
#include "ttool/mesh/preview.hpp"
#include "ttool/track/library_tracker_model.hpp"

namespace ttool::cli {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// A generated model with its QA, ready for the library; QA failures become one sentence.
struct GeneratedTool {
  ToolEntry entry;
  TriangleMesh mesh;
};

GeneratedTool generate_checked(const mesh::ParametricTool& tool, const mesh::GenerationOptions& options) {
  GeneratedTool out;
  out.mesh = mesh::generate_parametric_tool(tool, options);
  const mesh::MeshQADetails details = mesh::compute_mesh_qa_details(out.mesh);
  if (!details.qa.passes()) {
    std::string problems;
    for (const std::string& p : mesh::mesh_qa_problems(details)) problems += (problems.empty() ? "" : "; ") + p;
    throw Error(fmt::format("tool `{}` fails mesh QA ({}), so it was not added; change its parameters or report the "
                            "generator bug.",
                            tool.id, problems));
  }
  out.entry.id = tool.id;
  out.entry.typology = tool.typology->name;
  out.entry.nominal_dimensions_mm = tool.nominal_dimensions;
  out.entry.source = ToolSource::parametric;
  out.entry.provenance = tool.provenance;
  out.entry.provenance["triangle_budget"] = options.triangle_budget;
  out.entry.scale = ScaleCalibration{};  // generated in mm: exact
  out.entry.qa = details.qa;
  return out;
}

std::string summary(const ToolEntry& entry) {
  const Eigen::Vector3d size = entry.qa.bbox_max - entry.qa.bbox_min;
  return fmt::format("{}: {} triangles, {:.1f} mm^3, bbox {:.3f} x {:.3f} x {:.3f} mm", entry.id, entry.qa.triangles,
                     entry.qa.volume_mm3, size.x(), size.y(), size.z());
}

// The tracker's sparse viewpoint model, built right after a tool is added so that `ttool track`
// works on it at once (docs/tracker.md); `--no-tracker-model` skips it (prepare-tracker later).
struct TrackerModelStep {
  bool skip = false;
  track::ViewpointModelOptions options;
};

void add_tracker_model_options(CLI::App* command, TrackerModelStep& step) {
  command->add_flag("--no-tracker-model", step.skip,
                    "Do not build the tracker model (run `ttool library prepare-tracker ID` before `ttool track`)");
  command->add_option("--tracker-image-size", step.options.image_size,
                      "Silhouette size of the tracker model's views, pixels (300: half the time, coarser contours)")
      ->capture_default_str()
      ->check(CLI::Range(64, 8192));
}

void prepare_tracker_models(const ToolLibrary& lib, const std::vector<std::string>& ids, const TrackerModelStep& step) {
  if (step.skip) return;
  for (const std::string& id : ids) {
    const auto start = Clock::now();
    const track::ViewpointModel model = track::prepare_tracker_model(lib, id, step.options);
    std::printf("tracker model of %s: %zu views x %d points at %d px in %.2f s\n", id.c_str(), model.views.size(),
                model.points_per_view, model.image_size, seconds_since(start));
  }
}

std::size_t checked_budget(long long triangles) {
  if (triangles < 100) {
    throw Error(fmt::format("--triangles {} is too small; give at least 100 (the default is {}).", triangles,
                            mesh::GenerationOptions{}.triangle_budget));
  }
  return static_cast<std::size_t>(triangles);
}

void register_add_parametric(CLI::App& library) {
  CLI::App* command = library.add_subcommand(
      "add-parametric", "Generate one catalogue tool from its id (sizes) and a toolset recipe or --param values");
  struct Options {
    std::string id;
    std::string library;
    std::string toolset;
    std::vector<std::string> params;
    long long triangles = static_cast<long long>(mesh::GenerationOptions{}.triangle_budget);
    bool overwrite = false;
    TrackerModelStep tracker;
  };
  auto o = std::make_shared<Options>();
  command->add_option("id", o->id, "Tool id <typology>_<sizes in mm>, e.g. auger_drill_bit_20_235")->required();
  command->add_option("--library", o->library, "Library folder (created when missing)")->required();
  command->add_option("--toolset", o->toolset,
                      "Toolset recipe with the tool's catalogue values, e.g. recipes/toolsets/ttool-paper.yaml; a "
                      "tool it does not list takes the values of its first tool of the same typology");
  command->add_option("--param", o->params, "key=value, repeatable: overrides a recipe value (mm, degrees, counts)")
      ->allow_extra_args(false)
      ->take_all();
  command->add_option("--triangles", o->triangles, "Upper bound on the model's triangle count")->capture_default_str();
  command->add_flag("--overwrite", o->overwrite, "Replace the tool when the library already has it");
  add_tracker_model_options(command, o->tracker);
  command->footer(
      "Examples:\n"
      "  ttool library add-parametric auger_drill_bit_20_235 --toolset recipes/toolsets/ttool-paper.yaml --library lib\n"
      "  ttool library add-parametric auger_drill_bit_20_300 --toolset recipes/toolsets/ttool-paper.yaml "
      "--param flight_length=215 --library lib");
  on_run(command, [o] {
    std::vector<mesh::ParamOverride> overrides;
    for (const std::string& text : o->params) overrides.push_back(mesh::parse_param_option(text));
    std::optional<mesh::Toolset> toolset;
    if (!o->toolset.empty()) toolset = mesh::read_toolset(o->toolset);
    const mesh::ParametricTool tool =
        mesh::resolve_parametric_tool(o->id, toolset ? &*toolset : nullptr, overrides);
    if (toolset && !toolset->find(o->id)) {
      spdlog::info("{} is not in {}: its catalogue values come from `{}`, its sizes from its id", o->id, o->toolset,
                   tool.provenance["recipe"].value("template_tool", std::string("?")));
    }
    mesh::GenerationOptions options;
    options.triangle_budget = checked_budget(o->triangles);
    const auto start = Clock::now();
    GeneratedTool generated = generate_checked(tool, options);
    ToolLibrary lib = ToolLibrary::create_or_open(o->library);
    const ToolEntry stored = lib.add(generated.entry, generated.mesh, o->overwrite);
    std::printf("added %s (%.2f s) to %s\n", summary(stored).c_str(), seconds_since(start), o->library.c_str());
    prepare_tracker_models(lib, {stored.id}, o->tracker);
    return 0;
  });
}

void register_add_toolset(CLI::App& library) {
  CLI::App* command =
      library.add_subcommand("add-toolset", "Generate every tool of a toolset recipe into a library (QA-checked)");
  struct Options {
    std::string toolset;
    std::string library;
    long long triangles = static_cast<long long>(mesh::GenerationOptions{}.triangle_budget);
    bool overwrite = false;
    TrackerModelStep tracker;
  };
  auto o = std::make_shared<Options>();
  command->add_option("toolset", o->toolset, "Toolset recipe, e.g. recipes/toolsets/ttool-paper.yaml")->required();
  command->add_option("--library", o->library, "Library folder (created when missing)")->required();
  command->add_option("--triangles", o->triangles, "Upper bound on each model's triangle count")->capture_default_str();
  command->add_flag("--overwrite", o->overwrite, "Replace tools the library already has");
  add_tracker_model_options(command, o->tracker);
  on_run(command, [o] {
    const mesh::Toolset toolset = mesh::read_toolset(o->toolset);
    const std::vector<mesh::ParametricTool> tools = mesh::resolve_toolset(toolset);
    mesh::GenerationOptions options;
    options.triangle_budget = checked_budget(o->triangles);
    ToolLibrary lib = ToolLibrary::create_or_open(o->library);
    if (!o->overwrite) {
      for (const auto& tool : tools) {
        if (lib.contains(tool.id)) {
          throw Error(fmt::format("library {} already has a tool `{}`: pass --overwrite to replace the toolset's "
                                  "tools, or use another library.",
                                  o->library, tool.id));
        }
      }
    }

    // Tools are independent, so they are generated and checked in parallel; they are added to the
    // library in recipe order afterwards, and the first failure in that order is reported.
    const auto start = Clock::now();
    std::vector<std::optional<GeneratedTool>> generated(tools.size());
    std::vector<std::exception_ptr> failures(tools.size());
    {
      ProgressBar progress("generating " + toolset.name, tools.size(), "tools");
      tbb::parallel_for(std::size_t{0}, tools.size(), [&](std::size_t i) {
        try {
          generated[i] = generate_checked(tools[i], options);
        } catch (...) {
          failures[i] = std::current_exception();
        }
        progress.advance();
      });
      progress.finish();
    }
    for (const auto& failure : failures) {
      if (failure) std::rethrow_exception(failure);
    }
    const double generation_seconds = seconds_since(start);
    std::vector<std::string> ids;
    for (auto& g : generated) {
      const ToolEntry stored = lib.add(g->entry, g->mesh, o->overwrite);
      std::printf("added %s\n", summary(stored).c_str());
      ids.push_back(stored.id);
    }
    // Each model is built in parallel over its views, so the tools go one after another.
    prepare_tracker_models(lib, ids, o->tracker);
    std::printf("%zu tools of %s generated and QA-checked in %.2f s, written to %s in %.2f s total\n", tools.size(),
                o->toolset.c_str(), generation_seconds, o->library.c_str(), seconds_since(start));
    return 0;
  });
}

void register_preview(CLI::App& library) {
  CLI::App* command =
      library.add_subcommand("preview", "Draw a library model from four views into a PNG for a person to check");
  struct Options {
    std::string id;
    std::string library;
    std::string out;
    int width = 640;
    int height = 480;
  };
  auto o = std::make_shared<Options>();
  command->add_option("id", o->id, "Tool id, e.g. auger_drill_bit_20_235")->required();
  command->add_option("--library", o->library, "Library folder (holds library.json)")->required();
  command->add_option("--out", o->out, "PNG file to write")->required();
  command->add_option("--width", o->width, "Image width in pixels")->capture_default_str();
  command->add_option("--height", o->height, "Image height in pixels")->capture_default_str();
  on_run(command, [o] {
    const ToolLibrary lib = ToolLibrary::open(o->library);
    const ToolEntry entry = lib.get(o->id);
    const TriangleMesh model = read_mesh(lib.model_path(o->id));
    std::string sizes;
    for (const auto& [key, value] : entry.nominal_dimensions_mm) {
      sizes += fmt::format("{}{} {:g} mm", sizes.empty() ? "" : ", ", key, value);
    }
    const Eigen::Vector3d size = entry.qa.bbox_max - entry.qa.bbox_min;
    mesh::PreviewOptions options;
    options.width = o->width;
    options.height = o->height;
    options.text = {entry.id,
                    fmt::format("{} ({}): {}", entry.typology, to_string(entry.source), sizes.empty() ? "-" : sizes),
                    fmt::format("bbox {:.2f} x {:.2f} x {:.2f} mm, {} triangles, {:.0f} mm^3", size.x(), size.y(),
                                size.z(), entry.qa.triangles, entry.qa.volume_mm3)};
    mesh::write_preview_png(model, options, o->out);
    std::printf("wrote %s (%dx%d)\n", o->out.c_str(), o->width, o->height);
    return 0;
  });
}

}  // namespace

void register_library_parametric_commands(CLI::App& library) {
  register_add_parametric(library);
  register_add_toolset(library);
  register_preview(library);
}

}  // namespace ttool::cli
