#include "capture_eval.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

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

}  // namespace ttool::bench
