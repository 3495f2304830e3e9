// `ttool library prepare-tracker ID`: the tool's sparse viewpoint model for the runtime tracker,
// stored beside its mesh (docs/formats/tracker-model.md).
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "ttool/core/library.hpp"
#include "ttool/track/library_tracker_model.hpp"

namespace ttool::cli {

namespace {
struct PrepareTrackerOptions {
  std::string id;
  std::string library;
  track::ViewpointModelOptions model;
};
}  // namespace

void register_library_tracker_commands(CLI::App& library) {
  auto o = std::make_shared<PrepareTrackerOptions>();
  CLI::App* cmd = library.add_subcommand("prepare-tracker", "Precompute a tool's sparse viewpoint model for `ttool track`");
  cmd->add_option("id", o->id, "Tool id in the library")->required();
  cmd->add_option("--library", o->library, "Tool library folder")->required();
  cmd->add_option("--subdivisions", o->model.sphere_subdivisions, "Geodesic sphere subdivisions (4: 2,562 views)")->capture_default_str();
  cmd->add_option("--points", o->model.points_per_view, "Contour points kept per view")->capture_default_str();
  cmd->add_option("--sphere-radius", o->model.sphere_radius_mm,
                  "Distance of the views from the model centre, mm (0: max(250, 1.5 x bounding radius))")->capture_default_str();
  cmd->add_option("--image-size", o->model.image_size, "Silhouette image size, pixels")->capture_default_str();
  on_run(cmd, [o] {
    const ToolLibrary lib = ToolLibrary::open(o->library);
    const auto t0 = std::chrono::steady_clock::now();
    const track::ViewpointModel model = track::prepare_tracker_model(lib, o->id, o->model);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%s: %zu views x %d contour points in %.1f s -> %s\n", o->id.c_str(), model.views.size(), model.points_per_view,
                seconds, track::tracker_model_path(lib, o->id).string().c_str());
    return 0;
  });
}

}  // namespace ttool::cli
