#include "ttool/scan/mesh_stage.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "ttool/core/atomic_file.hpp"
#include "ttool/core/colmap_model.hpp"
#include "ttool/core/error.hpp"
#include "ttool/core/library.hpp"
#include "ttool/core/progress.hpp"
#include "ttool/mesh/parametric/typology_registry.hpp"
#include "ttool/mesh/mesh_qa.hpp"
#include "ttool/mesh/point_cloud_fusion.hpp"
#include "ttool/scale/board_print.hpp"
#include "ttool/scale/board_yaml.hpp"
#include "ttool/scan/scan_report.hpp"

namespace fs = std::filesystem;

namespace ttool::scan {

namespace {

using Clock = std::chrono::steady_clock;

constexpr double kCarvedAlphaPerVoxel = 6.0;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

nlohmann::json read_scan_json(const fs::path& workdir) {
  const fs::path file = workdir / "scan.json";
  std::ifstream in(file);
  if (!in) {
    throw Error(fmt::format("{} is missing; run `ttool scan IMAGES --board board.yaml --out {}` first.", file.string(),
                            workdir.string()));
  }
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw Error(fmt::format("{} is not valid JSON ({}); run `ttool scan` again to rewrite it.", file.string(), e.what()));
  }
}

// Paths scan.json recorded as given on the command line: relative ones are tried against the
// current folder, then against the WORKDIR's parent.
fs::path recorded_path(const nlohmann::json& value, const fs::path& workdir, const std::string& what,
                       const std::string& option) {
  if (!value.is_string()) {
    throw Error(fmt::format("{}/scan.json does not name the {}; give it with {}.", workdir.string(), what, option));
  }
  const fs::path p = value.get<std::string>();
  for (const fs::path& candidate : {p, workdir.parent_path() / p}) {
    if (fs::exists(candidate)) return candidate;
  }
  throw Error(fmt::format("the {} {} recorded in {}/scan.json is not there any more; give it with {}.", what,
                          p.string(), workdir.string(), option));
}

// The printed page as the segmenter expects it; `ttool board` prints a 10 mm margin by default.
mesh::BoardAppearance board_appearance(const scale::Board& board, double dpi = 100.0) {
  scale::PrintOptions print;
  print.dpi = dpi;
  const scale::BoardRaster raster = scale::render_board_raster(board, print);
  mesh::BoardAppearance a;
  a.gray = raster.image;
  // The raster carries the nominal design; board.yaml's millimetres are nominal x scale_correction.
  a.pixels_per_mm = dpi / 25.4 / board.scale_correction;
  a.origin_px = raster.pixel_of(Eigen::Vector3d::Zero());
  const Eigen::Vector2d size(raster.image.cols / a.pixels_per_mm, raster.image.rows / a.pixels_per_mm);
  const Eigen::Vector2d low = -(a.origin_px + Eigen::Vector2d::Constant(0.5)) / a.pixels_per_mm;
  a.page_mm = Eigen::AlignedBox2d(low, low + size);
  return a;
}

struct Photos {
  std::vector<std::string> names;
  std::vector<mesh::SilhouetteView> views;
  std::vector<fs::path> files;
};

Photos read_registered_photos(const SparseModel& model, const fs::path& images, bool progress) {
  Photos photos;
  std::vector<const ColmapImage*> sorted;
  for (const auto& [id, image] : model.images) sorted.push_back(&image);
  std::sort(sorted.begin(), sorted.end(), [](const ColmapImage* a, const ColmapImage* b) { return a->name < b->name; });
  std::optional<ProgressBar> bar;
  if (progress) bar.emplace("reading photos", sorted.size(), "images");
  for (const ColmapImage* image : sorted) {
    const fs::path file = images / image->name;
    cv::Mat bgr = cv::imread(file.string(), cv::IMREAD_COLOR);
    const Camera& camera = model.cameras.at(image->camera_id);
    if (bgr.empty()) {
      throw Error(fmt::format("cannot read the registered photo {}; put it back (the scan used it) or scan again "
                              "without it.",
                              file.string()));
    }
    if (bgr.cols != camera.width() || bgr.rows != camera.height()) {
      throw Error(fmt::format("the photo {} is {}x{} but its camera is {}x{}; give the photos this scan was made from.",
                              file.string(), bgr.cols, bgr.rows, camera.width(), camera.height()));
    }
    photos.names.push_back(image->name);
    photos.files.push_back(file);
    photos.views.push_back({std::move(bgr), camera, image->camera_from_world});
    if (bar) bar->advance();
  }
  if (bar) bar->finish();
  return photos;
}

std::vector<mesh::Silhouette> user_masks(const Photos& photos, const fs::path& dir) {
  std::vector<mesh::Silhouette> out;
  for (std::size_t i = 0; i < photos.names.size(); ++i) {
    const fs::path file = dir / (photos.names[i] + ".png");
    if (!fs::exists(file)) {
      throw Error(fmt::format("the mask {} is missing; give one NAME.png per registered photo in {} (white = tool).",
                              file.string(), dir.string()));
    }
    out.push_back({mesh::read_user_mask(file, photos.views[i].camera), 1.0, "user-supplied", cv::Mat()});
  }
  return out;
}

ReportInput report_input(const MeshStageOptions& o, const MeshStageResult& r, const Photos& photos,
                         const SparseModel& model, const scale::Board& board, const mesh::BoardAppearance& appearance,
                         const nlohmann::json& scan_json) {
  ReportInput in;
  in.tool_id = o.tool_id;
  in.title = fmt::format("Scan of {}", o.tool_id);
  std::map<std::string, const ColmapImage*> by_name;
  for (const auto& [id, image] : model.images) by_name[image.name] = &image;
  for (std::size_t i = 0; i < photos.names.size(); ++i) {
    ReportView v;
    v.name = photos.names[i];
    v.image = photos.files[i];
    v.mask = r.silhouettes[i].mask;
    v.mask_confidence = r.silhouettes[i].confidence;
    v.registered = true;
    v.camera = photos.views[i].camera;
    v.camera_from_world = photos.views[i].camera_from_world;
    in.views.push_back(std::move(v));
  }
  in.board_page_mm = appearance.page_mm;
  for (const scale::BoardPoint& c : board.all_corners()) in.board_points_mm.push_back(c.position_mm);
  in.board_from_model = r.frame.canonical_from_input.inverse();
  const auto& s = scan_json.value("scale", nlohmann::json());
  if (s.is_object()) {
    in.scale = s.value("mm_per_unit", 0.0);
    in.scale_ci_low = s.value("ci_low", 0.0);
    in.scale_ci_high = s.value("ci_high", 0.0);
    in.rms_mm = s.value("rms_mm", 0.0);
    // The board fit on the cameras the mesh was carved from: after the bundle adjustment when it ran.
    const nlohmann::json& fit = s.contains("after_bundle") ? s["after_bundle"] : s;
    if (fit.contains("residuals_mm")) in.scale_residuals_mm = fit["residuals_mm"].get<std::vector<double>>();
    in.rms_mm = fit.value("rms_mm", in.rms_mm);
  }
  in.model = r.model;
  in.qa = mesh_qa_checks(r.entry.qa);
  in.qa.push_back({"length", fmt::format("{:.2f} mm", r.frame.length_mm), ReportCheck::Verdict::info});
  in.qa.push_back({"diameter", fmt::format("{:.2f} mm", r.frame.diameter_mm), ReportCheck::Verdict::info});
  in.qa.push_back({"wrap offset after compensation", fmt::format("{:.3f} mm", r.wrap.mean_offset_after_mm),
                   ReportCheck::Verdict::info});
  double low_confidence = 0;
  for (const auto& sil : r.silhouettes) low_confidence += sil.confidence < o.hull.min_confidence ? 1 : 0;
  in.qa.push_back({"masks below the confidence floor", fmt::format("{:.0f} of {}", low_confidence, r.silhouettes.size()),
                   low_confidence > 0.25 * static_cast<double>(r.silhouettes.size()) ? ReportCheck::Verdict::fail
                                                                                      : ReportCheck::Verdict::info});
  in.provenance = r.entry.provenance;
  return in;
}

}  // namespace

MeshStageResult run_mesh_stage(const MeshStageOptions& o) {
  const auto start = Clock::now();
  validate_tool_id(o.tool_id, "--tool");
  const mesh::ToolShape shape = mesh::tool_shape_of_id(o.tool_id);
  if (!(o.hidden_length_mm >= 0.0)) throw Error("--hidden-length must be 0 or a positive length in mm.");
  const nlohmann::json scan_json = read_scan_json(o.workdir);
  if (!scan_json.value("metric", false)) {
    throw Error(fmt::format("the scan in {} has no metric scale (it was made without --board), and a library model must "
                            "be in mm; scan again with --board board.yaml.",
                            o.workdir.string()));
  }
  const fs::path images = o.images ? *o.images : recorded_path(scan_json.value("images_dir", nlohmann::json()),
                                                               o.workdir, "image folder", "--images");
  const fs::path board_file =
      o.board ? *o.board
              : recorded_path(scan_json["board"].value("file", nlohmann::json()), o.workdir, "board file", "--board");
  const SparseModel model = read_sparse_model(o.workdir / "sparse");
  const scale::Board board = scale::read_board_yaml(board_file);
  const mesh::BoardAppearance appearance = board_appearance(board);
  const mesh::CaptureVolume volume = mesh::default_capture_volume(appearance, o.capture_height_mm);
  // Open (and so check) the library before the long part, but write it only at the end.
  ToolLibrary library = ToolLibrary::create_or_open(o.library);
  if (!o.overwrite && library.contains(o.tool_id)) {
    throw Error(fmt::format("the library {} already has a tool {}; pick another --tool id or pass --overwrite.",
                            o.library.string(), o.tool_id));
  }

  MeshStageResult r;
  Photos photos = read_registered_photos(model, images, o.progress);
  r.image_names = photos.names;

  auto step = Clock::now();
  if (o.masks) {
    r.silhouettes = user_masks(photos, *o.masks);
  } else {
    spdlog::info("segmenting the tool head in {} photos", photos.views.size());
    mesh::SilhouetteOptions silhouette_options = o.silhouettes;
    // Doubt maps cost a pass per photo and an image per view in the carving: only when used.
    if (!mesh::counts_doubt(o.hull)) silhouette_options.doubt_band_px = 0;
    r.silhouettes = mesh::segment_silhouettes(photos.views, appearance, volume, silhouette_options);
  }
  mesh::write_silhouettes(o.workdir / "masks", photos.names, r.silhouettes);
  const double silhouette_seconds = seconds_since(step);

  step = Clock::now();
  std::vector<mesh::HullView> hull_views;
  for (std::size_t i = 0; i < photos.views.size(); ++i) {
    hull_views.push_back({photos.views[i].camera, photos.views[i].camera_from_world, r.silhouettes[i].mask,
                          r.silhouettes[i].confidence, r.silhouettes[i].doubt});
  }
  mesh::HullOptions hull = o.hull;
  hull.bounds_mm = volume.box_mm;
  // Never the board itself: the hull starts half a millimetre above the page.
  hull.bounds_mm.max().z() = std::min(hull.bounds_mm.max().z(), -0.5);
  spdlog::info("carving the visual hull at {} mm", hull.voxel_mm);
  const mesh::CarvedHull carved = mesh::carve_visual_hull(hull_views, hull);
  r.carve = carved.stats;
  hull_views.clear();
  for (auto& v : photos.views) v.bgr.release();  // the report reads the photos again for its thumbnails

  mesh::IsolatedTool tool = mesh::isolate_tool_head(carved, o.isolation);
  spdlog::info("isolated the tool head: cut at {:.2f} mm{}, {} points ({} side, {} cap, {} gap points added)",
               tool.stand_top_height_mm, tool.stand_height_given ? " (given)" : (tool.stand_found ? "" : " (no stand)"),
               tool.points.size(), tool.side_points_added, tool.cap_points_added, tool.gap_points_added);
  if (o.point_cloud) {
    mesh::FusionStats fusion;
    tool = mesh::fuse_point_cloud(tool, mesh::read_point_cloud_ply(*o.point_cloud, o.point_cloud_unit_scale), {},
                                  &fusion);
    spdlog::info("fused {} of {} points of {}", fusion.kept, fusion.cloud_points, o.point_cloud->string());
  }
  if (o.plate_thickness_mm > 0.0) {
    r.plate = mesh::press_into_plate(tool, o.plate_thickness_mm);
    spdlog::info("pressed {} points of the flat part ({:.0f} mm of the tool's height) into a {:.2f} mm plate and dropped "
                 "{} beyond its outline (the hull was {:.1f} mm thick); {} points left",
                 r.plate->points_pressed, r.plate->flat_height_mm, r.plate->thickness_mm, r.plate->points_dropped,
                 r.plate->hull_thickness_mm, tool.points.size());
  }
  if (shape == mesh::ToolShape::disc) {
    r.disc_clip = mesh::clip_to_tooth_circle(tool);
    if (r.disc_clip) {
      spdlog::info("dropped {} points beyond the blade's tip circle (radius {:.2f} mm from {} tips, limit {:.2f} mm)",
                   r.disc_clip->points_dropped, r.disc_clip->tip_radius_mm, r.disc_clip->tips, r.disc_clip->limit_mm);
    } else {
      spdlog::warn("no tooth-tip circle found on the blade's points; its outline is kept as carved");
    }
  }
  const double carve_seconds = seconds_since(step);

  step = Clock::now();
  spdlog::info("wrapping {} surface points watertight", tool.points.size());
  mesh::WrapOptions wrap_options = o.wrap;
  // Carved points: the wrap's general default (2.5 x the point spacing, ~0.75 mm at 0.25 mm
  // voxels) let the ball into the solid on rendered captures, which wrapped both sides of the
  // point shell (a double skin of ~1/50 of the volume); 6 voxels did not (docs/scan.md).
  if (!(wrap_options.alpha_mm > 0.0)) wrap_options.alpha_mm = kCarvedAlphaPerVoxel * carved.voxel_mm;
  const TriangleMesh wrapped = mesh::wrap_watertight(tool.points, wrap_options, &r.wrap);
  for (const auto& problem : r.wrap.problems) spdlog::warn("wrap: {}", problem);
  mesh::CanonicalFrameOptions frame_options;
  frame_options.shape = shape;
  frame_options.up = o.isolation.up;
  frame_options.hidden_length_mm = o.hidden_length_mm;
  if (r.plate) frame_options.flat_normal = r.plate->normal;
  r.frame = mesh::canonical_frame(wrapped, frame_options);
  r.model = mesh::transformed_mesh(wrapped, r.frame.canonical_from_input);
  MeshQA qa = mesh::compute_mesh_qa(r.model);
  if (!qa.passes() && r.wrap.qa.qa.passes()) {
    // The wrap is free of self-intersections in the coordinates it was built in, but rounding in
    // the rotation into the canonical frame can make near-touching faces cross (seen on a 1.4 mm
    // blade): wrap the points again in the canonical frame itself.
    spdlog::warn("the model failed QA once rotated into its canonical frame ({}); wrapping it again in that frame",
                 mesh::mesh_qa_problems(mesh::compute_mesh_qa_details(r.model)).front());
    std::vector<Eigen::Vector3d> canonical_points;
    canonical_points.reserve(tool.points.size());
    for (const auto& p : tool.points) canonical_points.push_back(r.frame.canonical_from_input * p);
    r.model = mesh::wrap_watertight(canonical_points, wrap_options, &r.wrap);
    for (const auto& problem : r.wrap.problems) spdlog::warn("wrap: {}", problem);
    qa = mesh::compute_mesh_qa(r.model);
  }
  if (!qa.passes()) {
    throw Error(fmt::format("the scanned model of {} fails QA ({}); check the masks in {}/masks and scan again.",
                            o.tool_id, mesh::mesh_qa_problems(mesh::compute_mesh_qa_details(r.model)).front(),
                            o.workdir.string()));
  }
  const double wrap_seconds = seconds_since(step);
  tool.points.clear();
  tool.normals.clear();
  r.isolated = std::move(tool);

  ToolEntry entry;
  entry.id = o.tool_id;
  // tool_shape_of_id above has checked that the id starts with a known typology.
  entry.typology = mesh::typology_of_id(o.tool_id)->name;
  entry.nominal_dimensions_mm = {{"length", r.frame.length_mm}, {"diameter", r.frame.diameter_mm}};
  entry.source = ToolSource::scan;
  const auto& s = scan_json["scale"];
  entry.scale.factor = s.value("mm_per_unit", 1.0);
  const nlohmann::json& final_fit = s.contains("after_bundle") ? s["after_bundle"] : s;
  // The scan reports a 95 % interval; the library records 1 sigma.
  entry.scale.relative_uncertainty = final_fit.value("relative_half_width", 0.0) / 1.96;
  entry.scale.method = "marker_board";
  entry.qa = qa;
  std::vector<std::string> low;
  for (std::size_t i = 0; i < r.silhouettes.size(); ++i) {
    if (r.silhouettes[i].confidence < o.hull.min_confidence) low.push_back(photos.names[i]);
  }
  std::vector<std::string> dropped;
  for (int v : r.carve.dropped_views) dropped.push_back(photos.names[static_cast<std::size_t>(v)]);
  entry.provenance = {
      {"method", "ttool scan: COLMAP cameras, board scale and bundle adjustment, silhouettes, visual hull, CGAL alpha wrap"},
      {"workdir", fs::absolute(o.workdir).lexically_normal().string()},
      {"images_dir", fs::absolute(images).lexically_normal().string()},
      {"images_used", photos.names},
      {"masks", o.masks ? "user-supplied" : "segmented"},
      {"views_dropped_by_carving", dropped},
      {"low_confidence_masks", low},
      {"board", board_file.string()},
      {"scale_mm_per_unit", entry.scale.factor},
      {"scale_relative_uncertainty_95", final_fit.value("relative_half_width", 0.0)},
      {"voxel_mm", carved.voxel_mm},
      {"stand_found", r.isolated.stand_found},
      {"stand_cut_height_mm", r.isolated.stand_top_height_mm},
      {"stand_height_given", r.isolated.stand_height_given},
      {"gap_points_added", r.isolated.gap_points_added},
      {"hidden_length_mm", o.hidden_length_mm},
      {"plate_thickness_mm", o.plate_thickness_mm},
      {"wrap", {{"alpha_mm", r.wrap.alpha_mm}, {"offset_mm", r.wrap.offset_mm},
                {"offset_compensated", r.wrap.offset_compensated}, {"mean_offset_after_mm", r.wrap.mean_offset_after_mm},
                {"triangles", r.wrap.triangles_final}}},
      {"frame", r.frame.convention},
      {"point_cloud", o.point_cloud ? o.point_cloud->string() : ""},
  };
  r.entry = library.add(entry, r.model, o.overwrite);

  r.seconds = seconds_since(start);
  r.summary = {{"format", "ttool-mesh"},
               {"version", 1},
               {"tool", o.tool_id},
               {"library", o.library.string()},
               {"length_mm", r.frame.length_mm},
               {"diameter_mm", r.frame.diameter_mm},
               {"triangles", r.model.faces.size()},
               {"volume_mm3", qa.volume_mm3},
               {"views", photos.names.size()},
               {"views_used_by_carving", r.carve.views_used},
               {"stand_cut_height_mm", r.isolated.stand_top_height_mm},
               {"stand_height_given", r.isolated.stand_height_given},
               {"roof_trim_top_height_mm", r.isolated.roof_trim_top_height_mm},
               {"plate", r.plate ? nlohmann::json{{"thickness_mm", r.plate->thickness_mm},
                                                  {"hull_thickness_mm", r.plate->hull_thickness_mm},
                                                  {"points_pressed", r.plate->points_pressed},
                                                  {"points_dropped", r.plate->points_dropped},
                                                  {"flat_height_mm", r.plate->flat_height_mm},
                                                  {"normal", {r.plate->normal.x(), r.plate->normal.y(), r.plate->normal.z()}}}
                                 : nlohmann::json(nullptr)},
               {"disc_clip", r.disc_clip ? nlohmann::json{{"tip_radius_mm", r.disc_clip->tip_radius_mm},
                                                          {"limit_mm", r.disc_clip->limit_mm},
                                                          {"tips", r.disc_clip->tips},
                                                          {"points_dropped", r.disc_clip->points_dropped}}
                                         : nlohmann::json(nullptr)},
               {"seconds", {{"silhouettes", silhouette_seconds}, {"carving", carve_seconds}, {"wrap", wrap_seconds},
                            {"total", r.seconds}}}};
  write_file_atomic(o.workdir / "mesh.json", r.summary.dump(2) + "\n");
  if (o.write_report) {
    r.report = write_scan_report(report_input(o, r, photos, model, board, appearance, scan_json), o.workdir);
  }
  return r;
}

}  // namespace ttool::scan
