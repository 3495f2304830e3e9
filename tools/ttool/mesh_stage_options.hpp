#pragma once
// The mesh-stage options `ttool mesh` and `ttool scan --tool` share, and the run that prints its
// figures and builds the tracker model.
#include <CLI/CLI.hpp>
#include <string>

#include "ttool/scan/mesh_stage.hpp"

namespace ttool::cli {

struct MeshStageCliOptions {
  std::string workdir, images, board;
  std::string tool, library, masks, point_cloud;
  double point_cloud_unit_scale = 1.0;
  double hidden_length_mm = 0.0;
  double stand_height_mm = 0.0;  // 0: find the stand's top automatically
  double plate_thickness_mm = 0.0;  // 0: not a flat tool
  double voxel_mm = 0.25;
  double alpha_mm = 0.0;  // 0: automatic (docs/wrap.md)
  // 1, not the library's automatic -1: measured better on rendered captures (docs/scan.md).
  int disagreeing_views = 1;
  int doubtful_views = -1;
  int mask_grow_px = 0;
  std::size_t triangles = 20000;
  bool overwrite = false;
  bool no_report = false;
  bool no_tracker_model = false;
  bool no_progress = false;
};

// --tool and --library are required when `required` (ttool mesh), optional otherwise (ttool scan).
void add_mesh_stage_options(CLI::App* command, MeshStageCliOptions& o, bool required = true);
scan::MeshStageOptions to_mesh_stage_options(const MeshStageCliOptions& o);
int run_mesh_stage_and_print(const scan::MeshStageOptions& s, const MeshStageCliOptions& o);

}  // namespace ttool::cli
