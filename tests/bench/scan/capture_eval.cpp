#include "capture_eval.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "mesh_clip.hpp"
#include "ttool/core/library.hpp"
#include "ttool/core/mesh_io.hpp"
#include "ttool/mesh/canonical_frame.hpp"
#include "ttool/mesh/mesh_compare.hpp"
#include "ttool/scale/similarity.hpp"

namespace ttool::bench {

CaptureRow evaluate_capture(const std::string& tool, const SparseModel& truth, const std::filesystem::path& scan_dir,
                            double seconds) {
  CaptureRow row;
  row.tool = tool;
  row.photos = truth.images.size();
  row.seconds = seconds;
  std::map<std::string, Eigen::Vector3d> true_centres;
  for (const auto& [id, image] : truth.images) true_centres[image.name] = image.centre();
  const SparseModel scanned = read_sparse_model(scan_dir / "sparse");
  row.registered = scanned.images.size();
  Eigen::Matrix3Xd from(3, static_cast<Eigen::Index>(row.registered)), to(3, static_cast<Eigen::Index>(row.registered));
  Eigen::Index i = 0;
  for (const auto& [id, image] : scanned.images) {
    from.col(i) = image.centre();
    to.col(i) = true_centres.at(image.name);
    row.centre_error_mm += (from.col(i) - to.col(i)).norm() / static_cast<double>(row.registered);
    ++i;
  }
  // truth = s R scanned + t: a scan that is too large by a factor k has s = 1 / k.
  const scale::Similarity s = scale::fit_similarity(from, to);
  row.scale_error_pct = (1.0 / s.scale - 1.0) * 100.0;
  for (Eigen::Index k = 0; k < from.cols(); ++k) {
    row.shape_error_mm += (s.apply(from.col(k)) - to.col(k)).norm() / static_cast<double>(from.cols());
  }
  std::ifstream in(scan_dir / "scan.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  const auto& sc = report.at("scale");
  row.scan_ci_half_pct = 100.0 * sc.at("relative_half_width").get<double>();
  row.corners_used = sc.at("corners_used").get<int>();
  row.board_rms_mm = sc.at("rms_mm").get<double>();
  return row;
}

void print_capture_row(const CaptureRow& r) {
  std::printf("%-30s registered %zu/%zu  scale error %+.3f %% (scan's 95 %% CI +-%.3f %%)  centres %.2f mm (%.2f mm after "
              "a similarity)  %d corners, RMS %.3f mm  %.0f s\n",
              r.tool.c_str(), r.registered, r.photos, r.scale_error_pct, r.scan_ci_half_pct, r.centre_error_mm, r.shape_error_mm,
              r.corners_used, r.board_rms_mm, r.seconds);
}

void print_capture_table(const std::vector<CaptureRow>& rows, const std::string& setup) {
  std::printf("\n%s; goal: every photo registers, |scale error| < 0.1 %% (aim 0.02 %%)\n\n", setup.c_str());
  std::printf("| tool | registered | scale error | scan's 95 %% CI | centre error (mm) | corners | board RMS (mm) | "
              "time (s) |\n|---|---|---|---|---|---|---|---|\n");
  for (const CaptureRow& r : rows) {
    std::printf("| %s | %zu/%zu | %+.3f %% | +-%.3f %% | %.2f | %d | %.3f | %.0f |\n", r.tool.c_str(), r.registered,
                r.photos, r.scale_error_pct, r.scan_ci_half_pct, r.centre_error_mm, r.corners_used, r.board_rms_mm,
                r.seconds);
  }
}

MeshRow evaluate_mesh(const std::string& tool, const std::filesystem::path& truth_library,
                      const std::filesystem::path& scan_library, const std::filesystem::path& scan_dir,
                      const MeshScoring& scoring, double seconds) {
  MeshRow row;
  row.tool = tool;
  row.seconds = seconds;
  const ToolLibrary scanned_lib = ToolLibrary::open(scan_library);
  const ToolLibrary truth_lib = ToolLibrary::open(truth_library);
  const TriangleMesh scanned = read_mesh(scanned_lib.model_path(tool));
  const TriangleMesh truth = read_mesh(truth_lib.model_path(tool));
  row.triangles = scanned.faces.size();
  if (std::ifstream in(scan_dir / "mesh.json"); in) {
    row.stand_cut_mm = nlohmann::json::parse(in).value("stand_cut_height_mm", 0.0);
  }
  mesh::CompareOptions compare;
  compare.shape = mesh::tool_shape_of_id(tool);
  compare.clip = true;
  Eigen::Vector3d cut_normal = Eigen::Vector3d::UnitZ();
  double cut_offset = scoring.hidden_length_mm;
  if (compare.shape == mesh::ToolShape::disc) {
    // The scan's x is up in the blade plane; the slot hid the rim below centre - (R - depth).
    double radius = 0.0;
    for (const auto& v : truth.vertices) radius = std::max(radius, std::hypot(v.x(), v.y()));
    cut_offset = -(radius - scoring.hidden_length_mm);
    // A first comparison finds the alignment that says where the scan's up lies on the truth.
    mesh::CompareOptions first = compare;
    first.clip = false;
    const auto rough = mesh::compare_meshes(scanned, truth, first);
    cut_normal = rough.alignment.linear() * Eigen::Vector3d::UnitX();
  }
  compare.clip_normal = cut_normal;
  compare.clip_offset_mm = cut_offset + 1.0;  // a millimetre of margin over the scan's flat cut
  const mesh::MeshComparison c = mesh::compare_meshes(scanned, truth, compare);
  row.chamfer_mm = c.chamfer_mm;
  row.hausdorff_mm = c.hausdorff_mm;
  row.length_error_mm = c.length_error_mm;
  row.diameter_error_mm = c.diameter_error_mm;
  row.scanned_length_mm = c.scanned_length_mm;
  row.truth_length_mm = c.truth_length_mm;
  row.scanned_diameter_mm = c.scanned_diameter_mm;
  row.truth_diameter_mm = c.truth_diameter_mm;
  const Eigen::Vector3d z = c.alignment.linear() * Eigen::Vector3d::UnitZ();
  row.frame_tilt_deg = std::acos(std::clamp(z.z(), -1.0, 1.0)) * 180.0 / M_PI;
  row.frame_offset_mm = c.alignment.translation().norm();
  const TriangleMesh visible_truth = clip_with_cap(truth, cut_normal, cut_offset);
  const TriangleMesh aligned = mesh::transformed_mesh(scanned, c.alignment);
  const mesh::SilhouetteIoU iou = mesh::silhouette_iou(aligned, visible_truth, *scoring.camera, scoring.views, 1);
  row.iou_mean = iou.mean;
  row.iou_min = iou.min;
  row.iou_stored_mean = mesh::silhouette_iou(scanned, visible_truth, *scoring.camera, scoring.views, 1).mean;
  row.ok = true;
  return row;
}

void print_mesh_row(const MeshRow& r) {
  if (!r.ok) {
    std::printf("%-30s no model: %s\n", r.tool.c_str(), r.failure.c_str());
    return;
  }
  std::printf("%-30s IoU %.4f (min %.4f, as stored %.4f)  frame %.2f deg, %.2f mm off  Chamfer %.3f mm (Hausdorff "
              "%.2f)  length %.2f vs %.2f (%+.2f) mm  diameter %.2f vs %.2f (%+.2f) mm  cut %.2f mm  %zu triangles  "
              "%.0f s\n",
              r.tool.c_str(), r.iou_mean, r.iou_min, r.iou_stored_mean, r.frame_tilt_deg, r.frame_offset_mm,
              r.chamfer_mm, r.hausdorff_mm,
              r.scanned_length_mm, r.truth_length_mm, r.length_error_mm, r.scanned_diameter_mm, r.truth_diameter_mm,
              r.diameter_error_mm, r.stand_cut_mm, r.triangles, r.seconds);
}

void print_mesh_table(const std::vector<MeshRow>& rows, const std::string& setup) {
  std::printf("\n%s; goal: IoU >= 0.98, Chamfer <= 0.3 mm, |length|, |diameter| error <= 0.2 mm, <= 300 s for 40 "
              "photos of 1600x1200\n\n",
              setup.c_str());
  std::printf("| tool | silhouette IoU mean (min) | IoU as stored | frame tilt (deg) | frame offset (mm) | Chamfer (mm) | "
              "Hausdorff (mm) | length error (mm) | diameter error (mm) | stand cut (mm) | ttool scan (s) |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const MeshRow& r : rows) {
    if (!r.ok) {
      std::printf("| %s | no model: %s | | | | | | | | | %.0f |\n", r.tool.c_str(), r.failure.c_str(), r.seconds);
      continue;
    }
    std::printf("| %s | %.4f (%.4f) | %.4f | %.2f | %.2f | %.3f | %.2f | %+.2f (%.2f vs %.2f) | %+.2f (%.2f vs %.2f) | "
                "%.2f | %.0f |\n",
                r.tool.c_str(), r.iou_mean, r.iou_min, r.iou_stored_mean, r.frame_tilt_deg, r.frame_offset_mm,
                r.chamfer_mm, r.hausdorff_mm,
                r.length_error_mm, r.scanned_length_mm, r.truth_length_mm, r.diameter_error_mm, r.scanned_diameter_mm,
                r.truth_diameter_mm, r.stand_cut_mm, r.seconds);
  }
}

}  // namespace ttool::bench
