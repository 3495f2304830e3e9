#include "mesh_stage_options.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdio>

#include "ttool/core/error.hpp"
#include "ttool/core/library.hpp"
#include "ttool/track/library_tracker_model.hpp"

namespace ttool::cli {

void add_mesh_stage_options(CLI::App* command, MeshStageCliOptions& o, bool required) {
  auto* tool = command->add_option("--tool", o.tool, "Library id of the scanned tool; its typology (e.g. twist_drill_bit_...) picks the frame");
  auto* library = command->add_option("--library", o.library, "Tool library the model goes into");
  if (required) {
    tool->required();
    library->required();
  }
  // `ttool scan --masks` already names COLMAP's feature masks, so there the tool's are --tool-masks.
  command->add_option(required ? "--masks" : "--tool-masks", o.masks,
                      "Your own silhouettes: DIR/<photo name>.png per registered photo, white = tool");
  command->add_option("--point-cloud", o.point_cloud, "A dense PLY in the board frame (mm) to fuse, e.g. COLMAP's fused.ply");
  command->add_option("--point-cloud-scale", o.point_cloud_unit_scale, "Multiply the PLY's coordinates by this (1000: metres)")->capture_default_str();
  command->add_option("--hidden-length", o.hidden_length_mm,
                      "Shank length hidden in the stand, mm: the model's origin goes this far below what was seen")->capture_default_str();
  command->add_option("--stand-height", o.stand_height_mm,
                      "Measured height of the stand's top above the board, mm: the model is cut flat there (0: found "
                      "automatically, which fails when the tool is wider than the stand)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 500.0));
  command->add_option("--plate-thickness", o.plate_thickness_mm,
                      "The thickness, mm, of a flat tool (saw blade, chain bar) or flat part (a spade bit's paddle), "
                      "as a calliper measures it: the flat part of the hull is pressed to it, since no photo sees it "
                      "edge-on (0: nothing flat)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 50.0));
  command->add_option("--voxel", o.voxel_mm, "Finest carving cell, mm")->capture_default_str()->check(CLI::Range(0.05, 5.0));
  command->add_option("--alpha", o.alpha_mm, "Alpha of the CGAL wrap, mm (0: 6 x the finest carving cell, docs/scan.md)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 20.0));
  command->add_option("--disagreeing-views", o.disagreeing_views,
                      "Silhouettes a point may fall outside and stay in the hull (-1: drop disagreeing views, then "
                      "carve exactly)")
      ->capture_default_str()
      ->check(CLI::Range(-1, 100));
  command->add_option("--doubtful-views", o.doubtful_views,
                      "Silhouettes a point may fall outside in all and stay in the hull, when beyond "
                      "--disagreeing-views of them exclude it only by background that its colour alone decided "
                      "(-1: as --disagreeing-views; docs/carving.md)")
      ->capture_default_str()
      ->check(CLI::Range(-1, 100));
  command->add_option("--mask-grow", o.mask_grow_px,
                      "Grow every segmented mask by this many pixels before carving (a missed tool pixel cuts the "
                      "hull, an extra one rarely survives the other views)")
      ->capture_default_str()
      ->check(CLI::Range(0, 10));
  command->add_option("--triangles", o.triangles, "Triangle budget of the model (the tracker's)")->capture_default_str()->check(CLI::Range(500, 2000000));
  command->add_flag("--overwrite", o.overwrite, "Replace a tool of the same id in the library");
  command->add_flag("--no-report", o.no_report, "Do not write WORKDIR/report.html");
  command->add_flag("--no-tracker-model", o.no_tracker_model, "Do not build the tracker's viewpoint model");
}

scan::MeshStageOptions to_mesh_stage_options(const MeshStageCliOptions& o) {
  scan::MeshStageOptions s;
  s.tool_id = o.tool;
  s.library = o.library;
  if (!o.masks.empty()) s.masks = o.masks;
  if (!o.point_cloud.empty()) s.point_cloud = o.point_cloud;
  s.point_cloud_unit_scale = o.point_cloud_unit_scale;
  s.hidden_length_mm = o.hidden_length_mm;
  s.isolation.stand_height_mm = o.stand_height_mm;
  s.plate_thickness_mm = o.plate_thickness_mm;
  s.hull.voxel_mm = o.voxel_mm;
  s.wrap.max_triangles = o.triangles;
  s.wrap.alpha_mm = o.alpha_mm;
  s.hull.max_disagreeing_views = o.disagreeing_views;
  s.hull.max_doubtful_disagreeing_views = o.doubtful_views;
  s.silhouettes.dilate_px = o.mask_grow_px;
  s.overwrite = o.overwrite;
  s.write_report = !o.no_report;
  s.progress = !o.no_progress;
  return s;
}

int run_mesh_stage_and_print(const scan::MeshStageOptions& s, const MeshStageCliOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const scan::MeshStageResult r = scan::run_mesh_stage(s);
  std::printf("masks: %zu photos, carved from %d; stand cut at %.2f mm above the board%s\n", r.silhouettes.size(),
              r.carve.views_used, r.isolated.stand_top_height_mm,
              r.isolated.stand_height_given ? " (the given --stand-height)"
                                            : (r.isolated.stand_found ? "" : " (no stand found)"));
  std::printf("added %s to %s: %zu triangles, length %.2f mm, diameter %.2f mm, volume %.1f mm^3 (%.1f s)\n",
              r.entry.id.c_str(), s.library.string().c_str(), r.model.faces.size(), r.frame.length_mm,
              r.frame.diameter_mm, r.entry.qa.volume_mm3, r.seconds);
  if (!o.no_tracker_model) {
    const ToolLibrary lib = ToolLibrary::open(s.library);
    const auto model = track::prepare_tracker_model(lib, r.entry.id, {});
    std::printf("tracker model: %zu views x %d points\n", model.views.size(), model.points_per_view);
  }
  if (r.report) std::printf("report: %s\n", r.report->string().c_str());
  std::printf("mesh stage done in %.1f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return 0;
}

}  // namespace ttool::cli
