// `ttool mesh WORKDIR --tool ID --library L`: the mesh stage alone on an existing `ttool scan`
// WORKDIR (silhouettes, visual hull, CGAL wrap, library entry, tracker model and HTML report).
// `ttool scan ... --tool ID --library L` runs the same stage right after the cameras.
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "mesh_stage_options.hpp"
#include "ttool/core/error.hpp"
#include "ttool/core/library.hpp"
#include "ttool/scan/mesh_stage.hpp"
#include "ttool/track/library_tracker_model.hpp"

namespace ttool::cli {

void register_mesh(CLI::App& app) {
  CLI::App* command = app.add_subcommand("mesh", "Silhouettes, carving and CGAL: a scan WORKDIR to a watertight library model");
  auto o = std::make_shared<MeshStageCliOptions>();
  command->add_option("WORKDIR", o->workdir, "The folder `ttool scan --out` wrote (sparse/, scan.json)")->required();
  command->add_option("--images", o->images, "Photo folder (default: the one scan.json records)");
  command->add_option("--board", o->board, "board.yaml (default: the one scan.json records)");
  add_mesh_stage_options(command, *o);
  command->footer(
      "Examples:\n"
      "  ttool mesh scans/drill --tool twist_drill_bit_8_120 --library lib --hidden-length 25\n"
      "  ttool mesh scans/drill --tool my_bit --library lib --masks my_masks/\n"
      "Outputs: WORKDIR/masks/, WORKDIR/mesh.json, WORKDIR/report.html and the library entry (docs/scan.md).");
  on_run(command, [o] {
    scan::MeshStageOptions s = to_mesh_stage_options(*o);
    s.workdir = o->workdir;
    if (!o->images.empty()) s.images = o->images;
    if (!o->board.empty()) s.board = o->board;
    return run_mesh_stage_and_print(s, *o);
  });
}

}  // namespace ttool::cli
