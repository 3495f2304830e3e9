#pragma once
// The HTML report of a scan that a person opens in a browser: photo thumbnails with the masks
// overlaid, a plot of the camera poses, six renders of the model, a histogram of the scale
// residuals and the QA table. docs/formats/scan-report.md describes the folder.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "ttool/core/camera.hpp"
#include "ttool/core/mesh_qa.hpp"
#include "ttool/core/triangle_mesh.hpp"

namespace ttool::scan {

// One photo of the scan. Lengths in mm, board frame (z into the board).
struct ReportView {
  std::string name;                 // as in the image folder, e.g. "img_0003.jpg"
  std::filesystem::path image;      // the photo itself, read for the thumbnail
  cv::Mat mask;                     // CV_8UC1 (non-zero = tool) at the photo's size, or empty
  double mask_confidence = 0.0;     // 0 … 1; shown only when the mask is not empty
  bool registered = false;          // false: no pose, so the view is left out of the pose plot
  std::optional<Camera> camera;     // needed for the frustum of a registered view
  Eigen::Isometry3d camera_from_world = Eigen::Isometry3d::Identity();
};

// One row of the QA table.
struct ReportCheck {
  enum class Verdict { pass, fail, info };
  std::string name;
  std::string value;
  Verdict verdict = Verdict::info;
};

struct ReportInput {
  std::string tool_id;
  std::string title;  // the page's heading; the tool id when empty
  std::vector<ReportView> views;
  // The board for the pose plot, in the board frame (mm): the printed page and the corner points.
  std::optional<Eigen::AlignedBox2d> board_page_mm;
  std::vector<Eigen::Vector3d> board_points_mm;
  // Where the model stands in the board frame; when set, its outline is drawn in the pose plot.
  std::optional<Eigen::Isometry3d> board_from_model;
  // Per board corner after the similarity fit (scale::ScaleEstimate); empty without a board.
  std::vector<double> scale_residuals_mm;
  double scale = 0.0;  // mm per SfM unit; 0 when the scan has no metric scale
  double scale_ci_low = 0.0;
  double scale_ci_high = 0.0;
  double rms_mm = 0.0;
  TriangleMesh model;  // canonical frame; empty when the mesh stage failed (the report says so)
  std::string model_missing_reason;  // shown when `model` is empty
  std::vector<ReportCheck> qa;
  std::vector<std::string> warnings;
  nlohmann::json provenance;  // shown verbatim (pretty-printed); null to leave it out
};

// Writes DIR/report.html and DIR/report/ (thumbnails, pose plot, histogram, model renders). All
// files are made in DIR/.report.new first, so a failure leaves the previous report as it was; the
// new folder then replaces DIR/report/ and report.html is written last, atomically. Same input,
// same bytes. Returns the path of report.html. Throws ttool::Error naming the file at fault.
std::filesystem::path write_scan_report(const ReportInput& input, const std::filesystem::path& dir);

// The rows of a MeshQA for the QA table: closed, manifold, self-intersections, orientation and
// volume pass or fail as MeshQA::passes() judges them; area, size and counts are information.
std::vector<ReportCheck> mesh_qa_checks(const MeshQA& qa);

// The parts of the report, each a pure function of its input so they can be tested alone.
namespace report {

struct ThumbnailOptions {
  int width = 320;
  cv::Scalar tint_bgr{60, 200, 60};     // mask fill, blended at `tint_alpha`
  double tint_alpha = 0.35;
  cv::Scalar contour_bgr{40, 255, 255};  // the mask's outline, drawn solid
};

// The photo resized to options.width (aspect kept), with the mask tinted and its outline drawn.
// Throws ttool::Error naming view.image when it cannot be read or the mask has another size.
cv::Mat mask_thumbnail(const ReportView& view, const ThumbnailOptions& options = {});

// Two panels of the board frame: the top view (x right, y down, looking along +z onto the board)
// and the side view (x right, height above the board −z up). Registered cameras are drawn with
// their centre, viewing direction and frustum; the legend counts the unregistered ones.
std::string camera_pose_svg(const ReportInput& input);

// A histogram of the residuals (mm) with the RMS marked; bins of a round width.
struct Histogram {
  double first_edge = 0.0;  // mm
  double bin_width = 0.0;   // mm
  std::vector<int> counts;
};
Histogram residual_histogram(const std::vector<double>& residuals_mm);
std::string residual_histogram_svg(const std::vector<double>& residuals_mm, double rms_mm);

// The model seen from +x, −x, +y, −y, +z and −z (the camera on that side of the model, looking at
// its centre), each fitted to the square image, rendered with a grey diffuse material under a
// soft studio light on a light background. Deterministic.
struct ModelView {
  std::string name;   // "+x" … "-z"
  std::string label;  // "from +x" with the direction the image's up points to
  cv::Mat image;      // CV_8UC3, BGR
};
std::vector<ModelView> render_model_views(const TriangleMesh& model, int size_px = 256, int samples_per_pixel = 8);

// Text for an HTML element or attribute: & < > " ' escaped.
std::string html_escape(const std::string& text);

}  // namespace report

}  // namespace ttool::scan
