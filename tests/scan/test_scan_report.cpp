// The scan's HTML report: every part is written and linked, the parts show what they claim, the
// same input gives the same bytes, a failed rewrite keeps the old report, and a real browser loads
// every image.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>

#include "run_command.hpp"
#include "test_data.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"
#include "ttool/mesh/mesh_qa.hpp"
#include "ttool/mesh/parametric/parametric_tool.hpp"
#include "ttool/mesh/parametric/toolset.hpp"
#include "ttool/scan/scan_report.hpp"

namespace {

namespace fs = std::filesystem;
using namespace ttool;
using namespace ttool::scan;

constexpr int kRingViews = 12;
constexpr int kResiduals = 24;

// Camera → board for a camera at `eye` looking at `target`, with the board's −z (height) up.
Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d up(0.0, 0.0, -1.0);
  const Eigen::Vector3d y = (-up + z * up.dot(z)).normalized();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() << y.cross(z), y, z;
  pose.translation() = eye;
  return pose;
}

// The model's exact silhouette: every triangle filled.
cv::Mat silhouette(const TriangleMesh& model, const Eigen::Isometry3d& camera_from_model, const Camera& camera) {
  cv::Mat mask(camera.height(), camera.width(), CV_8UC1, cv::Scalar(0));
  std::vector<cv::Point> pixels(model.vertices.size());
  for (std::size_t i = 0; i < model.vertices.size(); ++i) {
    const auto p = camera.project(camera_from_model * model.vertices[i]);
    pixels[i] = p ? cv::Point(static_cast<int>(std::lround(p->x())), static_cast<int>(std::lround(p->y()))) : cv::Point();
  }
  for (const auto& f : model.faces) {
    const cv::Point tri[3] = {pixels[f[0]], pixels[f[1]], pixels[f[2]]};
    cv::fillConvexPoly(mask, tri, 3, cv::Scalar(255));
  }
  return mask;
}

// A scan of a self-feeding bit standing at the board's centre, seen by a ring of cameras, plus
// one photo that did not register.
struct Fixture {
  ReportInput input;
  fs::path inputs;
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture fx;
    fx.inputs = ttool::test::scratch_dir("report_inputs");
    const auto toolset = mesh::read_toolset(ttool::test::source_dir() / "recipes/toolsets/ttool-paper.yaml");
    const auto tool = mesh::resolve_parametric_tool("self_feeding_bit_40_90", &toolset);
    mesh::GenerationOptions generation;
    generation.triangle_budget = 12000;
    ReportInput& in = fx.input;
    in.tool_id = tool.id;
    in.title = "Scan of self_feeding_bit_40_90";
    in.model = mesh::generate_parametric_tool(tool, generation);
    in.board_page_mm = Eigen::AlignedBox2d(Eigen::Vector2d(0, 0), Eigen::Vector2d(280, 208));
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 6; ++c) in.board_points_mm.emplace_back(50.0 + 36.0 * c, 50.0 + 36.0 * r, 0.0);
    }
    // The bit's axis (+z) points up, out of the board (−z), its shank 25 mm deep in the stand.
    const Eigen::Vector3d stand(140.0, 104.0, -30.0);
    in.board_from_model = Eigen::Translation3d(stand + Eigen::Vector3d(0, 0, 25.0)) *
                          Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
    const Camera camera = Camera::pinhole(640, 480, 700.0, 700.0, 319.5, 239.5);
    const Eigen::Vector3d target = stand + Eigen::Vector3d(0, 0, -35.0);
    cv::RNG rng(12345);
    for (int i = 0; i <= kRingViews; ++i) {
      const bool registered = i < kRingViews;
      const double a = 2.0 * M_PI * i / kRingViews + 0.3;
      const double height = 160.0 + 60.0 * (i % 3);
      const Eigen::Vector3d eye = target + Eigen::Vector3d(260.0 * std::cos(a), 260.0 * std::sin(a), -height);
      const Eigen::Isometry3d camera_from_world = look_at(eye, target).inverse();
      const cv::Mat mask = silhouette(in.model, camera_from_world * *in.board_from_model, camera);
      // A wooden-looking table with noise, the bit in steel grey.
      cv::Mat photo(480, 640, CV_8UC3);
      for (int y = 0; y < photo.rows; ++y) {
        for (int x = 0; x < photo.cols; ++x) {
          photo.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(60 + (x + 2 * y) % 40), static_cast<uchar>(110 + y / 8),
                                                static_cast<uchar>(170 + x / 16));
        }
      }
      cv::Mat noise(photo.size(), CV_8UC3);
      rng.fill(noise, cv::RNG::UNIFORM, 0, 25);
      photo += noise;
      photo.setTo(cv::Scalar(150, 150, 155), mask);
      const fs::path file = fx.inputs / fmt::format("img_{:04d}.jpg", i);
      cv::imwrite(file.string(), photo);
      ReportView view;
      view.name = file.filename().string();
      view.image = file;
      view.registered = registered;
      if (registered) {
        view.mask = mask;
        view.mask_confidence = 0.8 + 0.015 * i;
        view.camera = camera;
        view.camera_from_world = camera_from_world;
      }
      in.views.push_back(view);
    }
    for (int i = 0; i < kResiduals; ++i) in.scale_residuals_mm.push_back(std::abs(rng.gaussian(0.06)) + 0.01);
    double sum2 = 0.0;
    for (double r : in.scale_residuals_mm) sum2 += r * r;
    in.rms_mm = std::sqrt(sum2 / kResiduals);
    in.scale = 41.23;
    in.scale_ci_low = 41.19;
    in.scale_ci_high = 41.27;
    in.qa = mesh_qa_checks(mesh::compute_mesh_qa(in.model));
    in.qa.push_back({"silhouette IoU vs. masks", "0.91", ReportCheck::Verdict::fail});
    in.warnings = {"img_0012.jpg did not register"};
    in.provenance = {{"images", kRingViews + 1}, {"tool", tool.id}, {"note", "<synthetic> & \"quoted\""}};
    return fx;
  }();
  return f;
}

int count_of(const std::string& text, const std::string& needle) {
  int n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + needle.size())) ++n;
  return n;
}

std::vector<std::string> image_sources(const std::string& html) {
  std::vector<std::string> sources;
  const std::regex img("<img src=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), img); it != std::sregex_iterator(); ++it) {
    sources.push_back((*it)[1]);
  }
  return sources;
}

std::map<std::string, std::string> folder_bytes(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = read_file(e.path());
  }
  return files;
}

// Total images on the page: a thumbnail per photo, the pose plot, six renders, the histogram.
constexpr int kExpectedImages = kRingViews + 1 + 1 + 6 + 1;

TEST(ScanReport, WritesEveryPartAndLinksEachImageByARelativePath) {
  const Fixture& fx = fixture();
  const fs::path dir = ttool::test::scratch_dir("out");
  const fs::path page = write_scan_report(fx.input, dir);
  ASSERT_EQ(page, dir / "report.html");
  const std::string html = read_file(page);

  const auto sources = image_sources(html);
  EXPECT_EQ(static_cast<int>(sources.size()), kExpectedImages);
  for (const auto& src : sources) {
    EXPECT_EQ(src.rfind("report/", 0), 0u) << src;
    EXPECT_TRUE(fs::is_regular_file(dir / src)) << src;
  }
  for (int i = 0; i <= kRingViews; ++i) {
    const cv::Mat thumb = cv::imread((dir / "report/thumbs" / fmt::format("{:03d}_img_{:04d}.jpg", i, i)).string());
    ASSERT_FALSE(thumb.empty()) << i;
    EXPECT_EQ(thumb.cols, 320);
    EXPECT_EQ(thumb.rows, 240);
  }
  for (const char* name : {"pos_x", "neg_x", "pos_y", "neg_y", "pos_z", "neg_z"}) {
    const cv::Mat render = cv::imread((dir / "report/model" / fmt::format("view_{}.png", name)).string());
    ASSERT_FALSE(render.empty()) << name;
    EXPECT_EQ(render.size(), cv::Size(256, 256));
  }
  const std::string poses = read_file(dir / "report/camera_poses.svg");
  EXPECT_EQ(count_of(poses, "<g class=\"camera\""), 2 * kRingViews);  // once in each panel
  EXPECT_NE(poses.find(">1 photo not registered"), std::string::npos);
  EXPECT_EQ(count_of(poses, "class=\"model\""), 2);
  EXPECT_NE(poses.find(">12 registered cameras:"), std::string::npos);

  // The histogram's bars hold every residual.
  const std::string histogram = read_file(dir / "report/scale_residuals.svg");
  const std::regex bin("data-count=\"([0-9]+)\"");
  int counted = 0;
  for (auto it = std::sregex_iterator(histogram.begin(), histogram.end(), bin); it != std::sregex_iterator(); ++it) {
    counted += std::stoi((*it)[1]);
  }
  EXPECT_EQ(counted, kResiduals);

  EXPECT_EQ(count_of(html, "<tr class=\"fail\">"), 1);
  EXPECT_EQ(count_of(html, "<tr class=\"pass\">"), 5);  // the five verdicts of a valid mesh
  // The provenance JSON is shown escaped (its own \" escapes stay).
  EXPECT_NE(html.find("&lt;synthetic&gt; &amp; \\&quot;quoted\\&quot;"), std::string::npos);
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / ".report.new"));
  EXPECT_FALSE(fs::exists(dir / ".report.old"));
}

TEST(ScanReport, ThumbnailTintsTheMaskAndLeavesTheRestOfThePhoto) {
  const ReportView& view = fixture().input.views[3];
  report::ThumbnailOptions options;
  const cv::Mat thumb = report::mask_thumbnail(view, options);
  ReportView bare = view;
  bare.mask = cv::Mat();
  const cv::Mat plain = report::mask_thumbnail(bare, options);
  ASSERT_EQ(thumb.size(), cv::Size(320, 240));

  cv::Mat small_mask;
  cv::resize(view.mask, small_mask, thumb.size(), 0, 0, cv::INTER_AREA);
  // Well inside and well outside the mask, away from the outline.
  cv::Mat inside, outside;
  cv::erode(small_mask >= 128, inside, cv::Mat(), cv::Point(-1, -1), 2);
  cv::dilate(small_mask >= 128, outside, cv::Mat(), cv::Point(-1, -1), 2);
  outside = outside == 0;
  ASSERT_GT(cv::countNonZero(inside), 200);

  cv::Mat diff;
  cv::absdiff(thumb, plain, diff);
  const cv::Scalar outside_mean = cv::mean(diff, outside);
  EXPECT_EQ(outside_mean[0] + outside_mean[1] + outside_mean[2], 0.0);

  // Tinting by 35 % towards (60, 200, 60) moves the grey (150, 150, 155) to about (119, 167, 122).
  const cv::Scalar tinted = cv::mean(thumb, inside);
  const cv::Scalar original = cv::mean(plain, inside);
  EXPECT_NEAR(tinted[1] - original[1], 0.35 * (200.0 - original[1]), 4.0);
  EXPECT_NEAR(tinted[0] - original[0], 0.35 * (60.0 - original[0]), 4.0);

  // The outline colour appears along the mask's border.
  cv::Mat outline;
  cv::inRange(thumb, cv::Scalar(30, 245, 245), cv::Scalar(50, 255, 255), outline);
  cv::Mat border = (small_mask >= 128) - inside;
  EXPECT_GT(cv::countNonZero(outline & border), 50);
}

TEST(ScanReport, ModelRendersFitTheModelAndAreDeterministic) {
  const TriangleMesh& model = fixture().input.model;
  const auto views = report::render_model_views(model, 128, 2);
  ASSERT_EQ(views.size(), 6u);
  for (const auto& v : views) {
    ASSERT_EQ(v.image.size(), cv::Size(128, 128));
    // The background is uniform, so the model is every pixel that differs from the corner.
    const cv::Vec3b background = v.image.at<cv::Vec3b>(0, 0);
    cv::Mat differs;
    cv::absdiff(v.image, cv::Scalar(background[0], background[1], background[2]), differs);
    cv::Mat gray;
    cv::cvtColor(differs, gray, cv::COLOR_BGR2GRAY);
    const cv::Rect box = cv::boundingRect(gray > 12);
    // The renderer fits the model's larger extent to 86 % of the image.
    EXPECT_NEAR(std::max(box.width, box.height) / 128.0, 0.86, 0.04) << v.name;
    const double coverage = cv::countNonZero(gray > 12) / (128.0 * 128.0);
    EXPECT_GT(coverage, 0.05) << v.name;
    EXPECT_LT(coverage, 0.86 * 0.86) << v.name;
    // Shading, not a flat silhouette: the model's pixels span a range of greys.
    cv::Mat grey_image;
    cv::cvtColor(v.image, grey_image, cv::COLOR_BGR2GRAY);
    cv::Scalar mean, sigma;
    cv::meanStdDev(grey_image, mean, sigma, gray > 12);
    EXPECT_GT(sigma[0], 8.0) << v.name;
  }
  const auto again = report::render_model_views(model, 128, 2);
  for (std::size_t i = 0; i < views.size(); ++i) {
    EXPECT_EQ(cv::norm(views[i].image, again[i].image, cv::NORM_INF), 0.0) << views[i].name;
  }
}

TEST(ScanReport, HistogramBinsAreRoundAndHoldEveryResidual) {
  const std::vector<double> residuals{0.012, 0.018, 0.031, 0.044, 0.045, 0.047, 0.052, 0.09, 0.13, 0.21};
  const auto h = report::residual_histogram(residuals);
  EXPECT_DOUBLE_EQ(h.bin_width, 0.05);  // 0.21 / 5 bins rounds up to 0.05
  EXPECT_DOUBLE_EQ(h.first_edge, 0.0);
  ASSERT_EQ(h.counts.size(), 5u);
  EXPECT_EQ(h.counts, (std::vector<int>{6, 2, 1, 0, 1}));
  EXPECT_TRUE(report::residual_histogram({}).counts.empty());
  EXPECT_THROW(report::residual_histogram({0.1, std::nan("")}), Error);
}

TEST(ScanReport, SameInputGivesIdenticalBytes) {
  ReportInput input = fixture().input;
  input.views.resize(3);  // the determinism of the renders is all that matters here
  const fs::path a = ttool::test::scratch_dir("a"), b = ttool::test::scratch_dir("b");
  write_scan_report(input, a);
  write_scan_report(input, b);
  const auto files_a = folder_bytes(a), files_b = folder_bytes(b);
  EXPECT_EQ(files_a.size(), 3u + 1u + 6u + 1u + 1u);
  EXPECT_TRUE(files_a == files_b);
}

TEST(ScanReport, FailedRewriteKeepsThePreviousReport) {
  ReportInput input = fixture().input;
  input.views.resize(2);
  input.model = TriangleMesh{};  // the renders are not what this test is about
  const fs::path dir = ttool::test::scratch_dir("keep");
  write_scan_report(input, dir);
  const auto before = folder_bytes(dir);

  input.views[1].image = dir / "no_such_photo.jpg";
  input.title = "second attempt";
  try {
    write_scan_report(input, dir);
    FAIL() << "a missing photo must fail the report";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_photo.jpg"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(folder_bytes(dir) == before);
  EXPECT_FALSE(fs::exists(dir / ".report.new"));
}

TEST(ScanReport, RewriteReplacesTheOldFilesCompletely) {
  ReportInput input = fixture().input;
  input.views.resize(4);
  const fs::path dir = ttool::test::scratch_dir("replace");
  write_scan_report(input, dir);
  input.views.resize(1);
  input.model = TriangleMesh{};
  input.model_missing_reason = "carving left no voxels above the stand.";
  write_scan_report(input, dir);
  const std::string html = read_file(dir / "report.html");
  EXPECT_NE(html.find("No model: carving left no voxels above the stand."), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "report/model"));
  EXPECT_FALSE(fs::exists(dir / "report/thumbs/001_img_0001.jpg"));
  EXPECT_EQ(static_cast<int>(image_sources(html).size()), 1 + 1 + 1);
}

TEST(ScanReport, MaskOfAnotherSizeIsRefusedNamingThePhoto) {
  ReportView view = fixture().input.views[0];
  view.mask = cv::Mat(100, 100, CV_8UC1, cv::Scalar(255));
  try {
    report::mask_thumbnail(view);
    FAIL() << "a 100x100 mask on a 640x480 photo must be refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("img_0000.jpg"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("100x100"), std::string::npos) << e.what();
  }
}

// Headless Chromium opens the page from disk: every image must load and the page must not be blank.
TEST(ScanReport, RendersInHeadlessChromiumWithEveryImageLoaded) {
  const fs::path chromium = "/usr/bin/chromium";
  if (!fs::exists(chromium)) GTEST_SKIP() << "chromium is not installed; run scripts/install-deps.sh";
  const fs::path dir = ttool::test::scratch_dir("browser");
  const fs::path page = fs::absolute(write_scan_report(fixture().input, dir));
  const std::string common = fmt::format("timeout 60 {} --headless --no-sandbox --disable-gpu --user-data-dir={} ",
                                         chromium.string(), (dir / "profile").string());

  const auto dom = ttool::test::run_command(
      common + fmt::format("--virtual-time-budget=5000 --dump-dom file://{} 2>/dev/null", page.string()));
  ASSERT_EQ(dom.exit_code, 0) << dom.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom.output, m, std::regex("data-images-loaded=\"([0-9]+)/([0-9]+)\"")))
      << dom.output.substr(0, 2000);
  const int loaded = std::stoi(m[1]), total = std::stoi(m[2]);
  EXPECT_EQ(total, kExpectedImages);
  EXPECT_EQ(loaded, total);

  const fs::path shot = dir / "screenshot.png";
  const auto run = ttool::test::run_command(
      common + fmt::format("--virtual-time-budget=5000 --window-size=1280,2000 --screenshot={} file://{} 2>&1",
                           shot.string(), page.string()));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const cv::Mat image = cv::imread(shot.string());
  ASSERT_FALSE(image.empty()) << run.output;
  EXPECT_EQ(image.size(), cv::Size(1280, 2000));
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  cv::Scalar mean, sigma;
  cv::meanStdDev(grey, mean, sigma);
  EXPECT_GT(sigma[0], 20.0) << "the screenshot is nearly uniform: mean " << mean[0];
  // The thumbnails' tint is on screen: many pixels of the mask green.
  cv::Mat green;
  cv::inRange(image, cv::Scalar(80, 140, 80), cv::Scalar(140, 200, 140), green);
  EXPECT_GT(cv::countNonZero(green), 2000);
}

}  // namespace
