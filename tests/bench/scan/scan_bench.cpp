// fountain-P11 (Strecha et al. 2008; 11 photos at 3072x2048 with ground-truth cameras in metres):
// registered photos and the mean camera-centre error after a similarity to the ground truth, in
// mm, for ttool's COLMAP driver and for plain COLMAP defaults run the same way.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "bench_machine.hpp"
#include "ttool/core/error.hpp"
#include "ttool/scale/similarity.hpp"
#include "ttool/scan/image_set.hpp"
#include "ttool/scan/sfm.hpp"

namespace fs = std::filesystem;

namespace {

struct GroundTruth {
  Eigen::Matrix3d K;
  Eigen::Vector3d centre_mm;
};

// The .camera file: K (3 rows), 3 distortion values, R (3 rows), the centre C in metres, W H.
GroundTruth read_gt(const fs::path& file) {
  std::ifstream in(file);
  std::vector<double> v;
  double x;
  while (in >> x) v.push_back(x);
  if (v.size() != 26) throw ttool::Error(fmt::format("{} does not hold 26 numbers (K, distortion, R, C, W H).", file.string()));
  GroundTruth gt;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) gt.K(r, c) = v[static_cast<std::size_t>(3 * r + c)];
  gt.centre_mm = 1000.0 * Eigen::Vector3d(v[21], v[22], v[23]);
  return gt;
}

struct Row {
  std::string name;
  std::size_t registered = 0;
  double mean_mm = 0.0, max_mm = 0.0, seconds = 0.0;
};

Row evaluate(const std::string& name, const ttool::scan::SfmResult& r, const std::map<std::string, GroundTruth>& gt,
             double seconds) {
  Row row{name, r.model.images.size(), 0.0, 0.0, seconds};
  Eigen::Matrix3Xd from(3, static_cast<Eigen::Index>(row.registered)), to(3, static_cast<Eigen::Index>(row.registered));
  Eigen::Index i = 0;
  for (const auto& [id, image] : r.model.images) {
    from.col(i) = image.centre();
    to.col(i) = gt.at(image.name).centre_mm;
    ++i;
  }
  if (row.registered < 3) return row;
  const ttool::scale::Similarity s = ttool::scale::fit_similarity(from, to);
  for (Eigen::Index k = 0; k < from.cols(); ++k) {
    const double e = (s.apply(from.col(k)) - to.col(k)).norm();
    row.mean_mm += e / static_cast<double>(from.cols());
    row.max_mm = std::max(row.max_mm, e);
  }
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fountain-P11 camera centres: ttool's COLMAP driver against plain COLMAP defaults"};
  std::string data;
  double scale = 0.5;
  int threads = -1;
  std::string work = std::string(TTOOL_BINARY_DIR) + "/bench-scan";
  bool skip_defaults = false;
  app.add_option("--data", data, "shared/data folder (default: $TTOOL_REAL_DATA, else ../shared/data beside the repo)");
  app.add_option("--scale", scale, "Downscale the photos by this factor first (1 = full 3072x2048)")->capture_default_str();
  app.add_option("--threads", threads, "COLMAP threads (-1: all cores)")->capture_default_str();
  app.add_option("--work", work, "Scratch folder")->capture_default_str();
  app.add_flag("--skip-defaults", skip_defaults, "Do not run the plain COLMAP baseline");
  CLI11_PARSE(app, argc, argv);
  try {
    if (data.empty()) {
      const char* env = std::getenv("TTOOL_REAL_DATA");
      data = env ? env : (fs::path(TTOOL_SOURCE_DIR).parent_path() / "shared" / "data").string();
    }
    const fs::path root = fs::path(data) / "sfm" / "fountain-P11";
    const auto names = ttool::scan::list_images(root / "images");
    std::map<std::string, GroundTruth> gt;
    for (const auto& n : names) gt.emplace(n, read_gt(root / "gt_dense_cameras" / (n + ".camera")));

    // The photos at the benchmark's size, and the ground-truth K to match (cv::resize's mapping).
    const fs::path photos = fs::path(work) / fmt::format("photos_x{}", scale);
    fs::create_directories(photos);
    int width = 0, height = 0;
    for (const auto& n : names) {
      const fs::path out = photos / n;
      cv::Mat img = cv::imread((root / "images" / n).string(), cv::IMREAD_COLOR);
      width = img.cols;
      height = img.rows;
      if (fs::exists(out)) continue;
      if (scale != 1.0) cv::resize(img, img, cv::Size(), scale, scale, cv::INTER_AREA);
      cv::imwrite(out.string(), img, {cv::IMWRITE_JPEG_QUALITY, 95});
    }
    const Eigen::Matrix3d& K = gt.begin()->second.K;
    const ttool::Camera known = ttool::Camera::pinhole(width, height, K(0, 0), K(1, 1), K(0, 2), K(1, 2)).scaled(scale);

    std::printf("machine: %s\n", ttool::bench::machine_description().c_str());
    std::printf("fountain-P11: %zu photos at %dx%d (scale %.3g of 3072x2048)\n", names.size(), known.width(),
                known.height(), scale);
    std::vector<Row> rows;
    auto run = [&](const std::string& label, ttool::scan::SfmOptions options, const std::string& dir) {
      options.threads = threads;
      const auto start = std::chrono::steady_clock::now();
      const auto r = ttool::scan::run_sfm(photos, names, fs::path(work) / dir, options);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      rows.push_back(evaluate(label, r, gt, seconds));
      const Row& row = rows.back();
      std::printf("%-44s registered %zu/%zu  centre error mean %.2f mm, max %.2f mm  %.0f s\n", label.c_str(),
                  row.registered, names.size(), row.mean_mm, row.max_mm, row.seconds);
      std::fflush(stdout);
    };
    ttool::scan::SfmOptions fixed;
    fixed.camera.calibration = known;
    run("ttool (known K held fixed)", fixed, "fixed");
    run("ttool (self-calibrated OPENCV)", ttool::scan::SfmOptions{}, "self");
    if (!skip_defaults) {
      ttool::scan::SfmOptions defaults;
      defaults.colmap_defaults = true;
      run("COLMAP defaults (SIMPLE_RADIAL per photo)", defaults, "defaults");
    }
    std::printf("\n| run | registered | mean centre error (mm) | max (mm) | time (s) |\n|---|---|---|---|---|\n");
    for (const Row& r : rows) {
      std::printf("| %s | %zu/%zu | %.2f | %.2f | %.0f |\n", r.name.c_str(), r.registered, names.size(), r.mean_mm,
                  r.max_mm, r.seconds);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
