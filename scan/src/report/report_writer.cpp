#include <fmt/format.h>

#include <cctype>
#include <opencv2/imgcodecs.hpp>

#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"
#include "ttool/scan/scan_report.hpp"

namespace ttool::scan {

namespace fs = std::filesystem;
using report::html_escape;

namespace {

constexpr int kJpegQuality = 85;
constexpr int kRenderSize = 256;
constexpr int kRenderSamples = 8;

const char* kStyle = R"(body{font-family:sans-serif;margin:24px;color:#222;max-width:1180px}
h1{margin-bottom:4px}h2{margin-top:32px;border-bottom:1px solid #ccc}
.summary{color:#444}.warnings{background:#fff6d8;border:1px solid #e0c060;padding:8px 8px 8px 28px}
.grid{display:flex;flex-wrap:wrap;gap:10px}figure{margin:0;font-size:12px;text-align:center}
figure img{display:block;border:1px solid #ccc}.unregistered figcaption{color:#a03030}
.missing{background:#fde4e4;border:1px solid #d08080;padding:8px}
table.qa{border-collapse:collapse}table.qa td,table.qa th{border:1px solid #bbb;padding:4px 10px;text-align:left}
tr.pass td.verdict{background:#d6f2d6}tr.fail td.verdict{background:#f6d0d0;font-weight:bold}
pre{background:#f4f4f4;padding:8px;overflow:auto;font-size:12px})";

// Every image is counted once the page has loaded; a headless browser reads the result.
const char* kImagesLoadedScript = R"(<script>
window.addEventListener("load", function () {
  var images = Array.prototype.slice.call(document.images);
  var loaded = images.filter(function (i) { return i.complete && i.naturalWidth > 0; }).length;
  document.body.dataset.imagesLoaded = loaded + "/" + images.length;
});
</script>
)";

// A file name made of the view's index and its name, safe in any file system and URL.
std::string thumbnail_name(std::size_t index, const std::string& view_name) {
  std::string stem = fs::path(view_name).stem().string();
  for (char& c : stem) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
  }
  return fmt::format("{:03d}_{}.jpg", index, stem.empty() ? "view" : stem);
}

std::string encode(const cv::Mat& image, const std::string& ext, const fs::path& target) {
  std::vector<uchar> bytes;
  std::vector<int> params;
  if (ext == ".jpg") params = {cv::IMWRITE_JPEG_QUALITY, kJpegQuality};
  if (!cv::imencode(ext, image, bytes, params)) {
    throw Error(fmt::format("report: OpenCV could not encode {}; check the OpenCV installation.", target.string()));
  }
  return std::string(bytes.begin(), bytes.end());
}

void make_dirs(const fs::path& path) {
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec) {
    throw Error(fmt::format("report: cannot create the folder {} ({}); check that its parent is writable.",
                            path.string(), ec.message()));
  }
}

std::string img_tag(const std::string& src, int width, int height, const std::string& alt) {
  return fmt::format("<img src=\"{}\" width=\"{}\" height=\"{}\" alt=\"{}\">", html_escape(src), width, height,
                     html_escape(alt));
}

std::string summary_html(const ReportInput& in) {
  int registered = 0, masked = 0;
  for (const auto& v : in.views) {
    registered += v.registered ? 1 : 0;
    masked += v.mask.empty() ? 0 : 1;
  }
  std::string s = fmt::format("<p class=\"summary\">Tool <code>{}</code> · {} photos, {} registered, {} with a mask",
                              html_escape(in.tool_id), in.views.size(), registered, masked);
  if (in.scale > 0.0) {
    s += fmt::format(" · scale {:.6g} mm per SfM unit [{:.6g}, {:.6g}] · board RMS {:.3f} mm", in.scale,
                     in.scale_ci_low, in.scale_ci_high, in.rms_mm);
  } else {
    s += " · no metric scale";
  }
  s += "</p>\n";
  if (!in.warnings.empty()) {
    s += "<ul class=\"warnings\">\n";
    for (const auto& w : in.warnings) s += "<li>" + html_escape(w) + "</li>\n";
    s += "</ul>\n";
  }
  return s;
}

std::string qa_html(const std::vector<ReportCheck>& qa) {
  if (qa.empty()) return "<p>No quality checks were run.</p>\n";
  std::string s = "<table class=\"qa\">\n<tr><th>check</th><th>value</th><th>result</th></tr>\n";
  for (const auto& row : qa) {
    const char* cls = row.verdict == ReportCheck::Verdict::pass   ? "pass"
                      : row.verdict == ReportCheck::Verdict::fail ? "fail"
                                                                  : "info";
    const char* verdict = row.verdict == ReportCheck::Verdict::info ? "" : cls;
    s += fmt::format("<tr class=\"{}\"><td>{}</td><td>{}</td><td class=\"verdict\">{}</td></tr>\n", cls,
                     html_escape(row.name), html_escape(row.value), verdict);
  }
  return s + "</table>\n";
}

// Writes every asset into `staging` (named as `report/...` in the page) and returns the page.
std::string write_assets_and_page(const ReportInput& in, const fs::path& staging) {
  const std::string title = in.title.empty() ? in.tool_id : in.title;
  std::string html = fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{0}</title>\n<style>\n{1}\n"
      "</style>\n</head>\n<body>\n<h1>{0}</h1>\n",
      html_escape(title), kStyle);
  html += summary_html(in);

  html += "<h2>Photos and masks</h2>\n<div class=\"grid\">\n";
  make_dirs(staging / "thumbs");
  for (std::size_t i = 0; i < in.views.size(); ++i) {
    const ReportView& view = in.views[i];
    const std::string name = thumbnail_name(i, view.name);
    const cv::Mat thumb = report::mask_thumbnail(view);
    write_file_atomic(staging / "thumbs" / name, encode(thumb, ".jpg", staging / "thumbs" / name));
    std::string caption = html_escape(view.name);
    if (!view.mask.empty()) caption += fmt::format(" · mask {:.2f}", view.mask_confidence);
    if (!view.registered) caption += " · not registered";
    html += fmt::format("<figure class=\"{}\">{}<figcaption>{}</figcaption></figure>\n",
                        view.registered ? "registered" : "unregistered",
                        img_tag("report/thumbs/" + name, thumb.cols, thumb.rows, view.name), caption);
  }
  html += "</div>\n";

  html += "<h2>Camera poses</h2>\n";
  const std::string poses = report::camera_pose_svg(in);
  write_file_atomic(staging / "camera_poses.svg", poses);
  html += "<p>" + img_tag("report/camera_poses.svg", 1080, 484, "camera poses in the board frame") + "</p>\n";

  html += "<h2>Model</h2>\n";
  if (in.model.faces.empty()) {
    html += fmt::format("<p class=\"missing\">No model: {}</p>\n",
                        html_escape(in.model_missing_reason.empty() ? "the mesh stage produced no mesh."
                                                                    : in.model_missing_reason));
  } else {
    make_dirs(staging / "model");
    html += "<div class=\"grid\">\n";
    for (const auto& view : report::render_model_views(in.model, kRenderSize, kRenderSamples)) {
      const std::string file = fmt::format("view_{}_{}.png", view.name[0] == '+' ? "pos" : "neg", view.name.substr(1));
      write_file_atomic(staging / "model" / file, encode(view.image, ".png", staging / "model" / file));
      html += fmt::format("<figure>{}<figcaption>{}</figcaption></figure>\n",
                          img_tag("report/model/" + file, view.image.cols, view.image.rows, view.label),
                          html_escape(view.label));
    }
    html += "</div>\n";
  }

  html += "<h2>Scale residuals</h2>\n";
  if (in.scale_residuals_mm.empty()) {
    html += "<p>No residuals: the scan has no board scale.</p>\n";
  } else {
    write_file_atomic(staging / "scale_residuals.svg",
                      report::residual_histogram_svg(in.scale_residuals_mm, in.rms_mm));
    html += "<p>" + img_tag("report/scale_residuals.svg", 640, 300, "histogram of the scale residuals") + "</p>\n";
  }

  html += "<h2>Quality checks</h2>\n" + qa_html(in.qa);
  if (!in.provenance.is_null()) {
    html += "<h2>Provenance</h2>\n<pre>" + html_escape(in.provenance.dump(2)) + "</pre>\n";
  }
  html += kImagesLoadedScript;
  html += "</body>\n</html>\n";
  return html;
}

}  // namespace

fs::path write_scan_report(const ReportInput& input, const fs::path& dir) {
  make_dirs(dir);
  const fs::path staging = dir / ".report.new";
  const fs::path retired = dir / ".report.old";
  const fs::path assets = dir / "report";
  const fs::path page = dir / "report.html";
  std::error_code ec;
  fs::remove_all(staging, ec);  // leftovers of an interrupted run
  fs::remove_all(retired, ec);
  make_dirs(staging);
  std::string html;
  try {
    html = write_assets_and_page(input, staging);
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
  // The assets switch by two renames, then the page that names them is replaced atomically.
  if (fs::exists(assets)) {
    fs::rename(assets, retired, ec);
    if (ec) {
      throw Error(fmt::format("report: cannot move the old {} aside ({}); close programs using it and run again.",
                              assets.string(), ec.message()));
    }
  }
  fs::rename(staging, assets, ec);
  if (ec) {
    std::error_code restore;
    if (fs::exists(retired)) fs::rename(retired, assets, restore);
    throw Error(fmt::format("report: cannot move the new report into {} ({}); check that {} is writable.",
                            assets.string(), ec.message(), dir.string()));
  }
  write_file_atomic(page, html);
  fs::remove_all(retired, ec);
  return page;
}

}  // namespace ttool::scan
