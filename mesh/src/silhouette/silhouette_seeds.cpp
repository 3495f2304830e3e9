// Seed labels from the board: on the page, a pixel that follows the printed pattern is board (lit
// or shadowed: a shadow scales the pattern, it does not erase it); a pixel that breaks it is
// object. Off the page the board says nothing, and outside the volume's projection nothing may be
// object. Definite labels are kept away from every other label by an erosion, because GrabCut can
// never overturn them.
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "ttool/mesh/silhouette.hpp"

namespace ttool::mesh {

namespace {

// The print varies inside the texture window when its luminance spread (0..1 units) exceeds this.
constexpr double kTexturedSpread = 0.12;

cv::Mat box_mean(const cv::Mat& image, int window) {
  cv::Mat mean;
  cv::boxFilter(image, mean, CV_32F, cv::Size(window, window), cv::Point(-1, -1), true, cv::BORDER_REPLICATE);
  return mean;
}

cv::Mat eroded(const cv::Mat& mask, int radius) {
  if (radius <= 0) return mask.clone();
  cv::Mat out;
  cv::erode(mask, out, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1)),
            cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(255));
  return out;
}

// The texture test: the print varies inside the window (its luminance spread exceeds
// kTexturedSpread) and the window lies wholly on the page, since windows that reach off it mix
// paper with the table. `mean_e` and `mean_ee` are the window means of the print and its square.
// CV_8UC1, 255 = patterned.
cv::Mat patterned_print(const ExpectedBoard& expected, int window, const cv::Mat& mean_e, const cv::Mat& mean_ee) {
  const cv::Mat page_core = eroded(expected.on_page, window / 2);
  cv::Mat patterned = cv::Mat::zeros(expected.on_page.size(), CV_8UC1);
  for (int v = 0; v < patterned.rows; ++v) {
    const auto* core = page_core.ptr<std::uint8_t>(v);
    const auto* me = mean_e.ptr<float>(v);
    const auto* mee = mean_ee.ptr<float>(v);
    auto* out = patterned.ptr<std::uint8_t>(v);
    for (int u = 0; u < patterned.cols; ++u) {
      const double var_e = std::max(0.0, static_cast<double>(mee[u]) - me[u] * me[u]);
      if (core[u] && std::sqrt(var_e) > kTexturedSpread) out[u] = 255;
    }
  }
  return patterned;
}

}  // namespace

cv::Mat board_verdicts(const cv::Mat& gray, const ExpectedBoard& expected, const PhotometricFit& fit,
                       const SilhouetteOptions& options) {
  const int window = std::max(3, options.texture_window_px | 1);
  cv::Mat observed;
  gray.convertTo(observed, CV_32F, 1.0 / 255.0);
  const cv::Mat& e = expected.luminance;
  const cv::Mat mean_e = box_mean(e, window);
  const cv::Mat mean_o = box_mean(observed, window);
  const cv::Mat mean_ee = box_mean(e.mul(e), window);
  const cv::Mat mean_oo = box_mean(observed.mul(observed), window);
  const cv::Mat mean_eo = box_mean(e.mul(observed), window);
  const cv::Mat patterned = patterned_print(expected, window, mean_e, mean_ee);

  cv::Mat verdicts(gray.size(), CV_8UC1, cv::Scalar(kOffPage));
  for (int v = 0; v < gray.rows; ++v) {
    const auto* page = expected.on_page.ptr<std::uint8_t>(v);
    const auto* textured = patterned.ptr<std::uint8_t>(v);
    const auto* g = gray.ptr<std::uint8_t>(v);
    const auto* predicted = fit.predicted.ptr<float>(v);
    const auto* contrast = fit.contrast.ptr<float>(v);
    const auto* me = mean_e.ptr<float>(v);
    const auto* mo = mean_o.ptr<float>(v);
    const auto* mee = mean_ee.ptr<float>(v);
    const auto* moo = mean_oo.ptr<float>(v);
    const auto* meo = mean_eo.ptr<float>(v);
    auto* out = verdicts.ptr<std::uint8_t>(v);
    for (int u = 0; u < gray.cols; ++u) {
      if (!page[u]) continue;
      const double residual = (g[u] - predicted[u]) / contrast[u];
      const double var_e = std::max(0.0, static_cast<double>(mee[u]) - me[u] * me[u]);
      const double var_o = std::max(0.0, static_cast<double>(moo[u]) - mo[u] * mo[u]);
      std::uint8_t verdict = kUndecided;
      if (textured[u]) {
        const double correlation = (meo[u] - me[u] * mo[u]) / std::sqrt(var_e * var_o + 1e-12);
        if (correlation >= options.board_correlation) {
          verdict = kBoard;
        } else if (correlation <= options.object_correlation && std::abs(residual) >= options.board_residual) {
          // The window may reach over an object edge: the pixel itself must break the print too.
          verdict = kObject;
        }
      }
      if (verdict == kUndecided) {
        if (std::abs(residual) < options.board_residual) {
          verdict = kBoard;
        } else if (residual > options.object_residual) {
          verdict = kObject;
        } else if (residual < -options.object_residual) {
          verdict = kDarker;
        }
      }
      out[u] = verdict;
    }
  }
  return verdicts;
}

cv::Mat silhouette_seeds(const cv::Mat& verdicts, const PixelRays& rays, const SilhouetteOptions& options,
                         const cv::Mat& bound) {
  const int window = std::max(3, options.texture_window_px | 1);
  const cv::Mat object = verdicts == kObject;
  cv::Mat seeds(verdicts.size(), CV_8UC1, cv::Scalar(cv::GC_PR_BGD));
  if (!bound.empty()) seeds.setTo(cv::GC_PR_FGD, (verdicts == kOffPage) & bound);
  seeds.setTo(cv::GC_PR_FGD, object | (verdicts == kDarker) | (verdicts == kTableColoured));
  seeds.setTo(cv::GC_FGD, eroded(object, 1));
  seeds.setTo(cv::GC_BGD, eroded(verdicts == kBoard, window / 2 + 1));
  const cv::Mat plane_seen = (verdicts == kTable) | (verdicts == kShadow);
  seeds.setTo(cv::GC_PR_BGD, plane_seen);
  seeds.setTo(cv::GC_BGD, eroded(plane_seen, 2));
  if (!bound.empty()) {
    // Inside the bound, off the page, with no table pixel near: the table test found the ray
    // blocked, and the other views left the space there: the object itself.
    cv::Mat near_table;
    const int r = std::max(0, options.table_margin_px);
    cv::dilate((verdicts == kTable) | (verdicts == kTableColoured), near_table,
               cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)));
    seeds.setTo(cv::GC_FGD, (verdicts == kOffPage) & bound & (near_table == 0));
    seeds.setTo(cv::GC_BGD, bound == 0);
  }
  seeds.setTo(cv::GC_BGD, rays.in_volume == 0);
  return seeds;
}

cv::Mat doubtful_background(const cv::Mat& mask, const cv::Mat& verdicts, const ExpectedBoard& expected,
                            const PixelRays& rays, const SilhouetteOptions& options) {
  cv::Mat doubt = cv::Mat::zeros(mask.size(), CV_8UC1);
  if (options.doubt_band_px <= 0 || cv::countNonZero(mask) == 0) return doubt;
  const int window = std::max(3, options.texture_window_px | 1);
  const cv::Mat& e = expected.luminance;
  // board_verdicts' own texture test: where it held, a board verdict came from the pattern.
  const cv::Mat patterned = patterned_print(expected, window, box_mean(e, window), box_mean(e.mul(e), window));
  const cv::Mat colour_only = ((verdicts == kBoard) & ~patterned) | (verdicts == kUndecided) | (verdicts == kDarker) |
                              (verdicts == kTableColoured);
  const int r = options.doubt_band_px;
  cv::Mat near;
  cv::dilate(mask, near, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)));
  doubt.setTo(255, colour_only & near & (mask == 0) & (rays.in_volume != 0));
  return doubt;
}

}  // namespace ttool::mesh
