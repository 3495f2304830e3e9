// How bright paper and ink are in this photo, cell by cell over the page. Light is uneven and the
// renderer/camera tone curve is unknown, so no global model holds; medians per cell (of pixels the
// print says are paper, and of those it says are ink) stand up to an object covering part of a cell.
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "ttool/mesh/silhouette.hpp"

namespace ttool::mesh {

namespace {

// Expected luminance at or above this is paper, at or below kInk is ink; edges in between are
// left out of the level estimates.
constexpr float kPaper = 0.85f;
constexpr float kInk = 0.15f;
constexpr std::size_t kMinSamples = 12;

double median(std::vector<float>& values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// Cells without an estimate take the mean of their estimated neighbours, ring by ring, so the
// grid is complete and smooth where data was missing; a grid with no data at all takes `fallback`.
void fill_missing(cv::Mat& levels, cv::Mat& known, double fallback) {
  if (cv::countNonZero(known) == 0) {
    levels.setTo(fallback);
    known.setTo(1);
    return;
  }
  while (cv::countNonZero(known) < static_cast<int>(known.total())) {
    cv::Mat next_levels = levels.clone();
    cv::Mat next_known = known.clone();
    for (int r = 0; r < levels.rows; ++r) {
      for (int c = 0; c < levels.cols; ++c) {
        if (known.at<std::uint8_t>(r, c)) continue;
        double sum = 0.0;
        int n = 0;
        for (int dr = -1; dr <= 1; ++dr) {
          for (int dc = -1; dc <= 1; ++dc) {
            const int rr = r + dr;
            const int cc = c + dc;
            if (rr < 0 || cc < 0 || rr >= levels.rows || cc >= levels.cols || !known.at<std::uint8_t>(rr, cc)) continue;
            sum += levels.at<double>(rr, cc);
            ++n;
          }
        }
        if (n > 0) {
          next_levels.at<double>(r, c) = sum / n;
          next_known.at<std::uint8_t>(r, c) = 1;
        }
      }
    }
    levels = next_levels;
    known = next_known;
  }
}

// Bilinear between cell centres.
double sample_grid(const cv::Mat& grid, double gx, double gy) {
  gx = std::clamp(gx - 0.5, 0.0, grid.cols - 1.0);
  gy = std::clamp(gy - 0.5, 0.0, grid.rows - 1.0);
  const int x0 = std::min(static_cast<int>(gx), std::max(grid.cols - 2, 0));
  const int y0 = std::min(static_cast<int>(gy), std::max(grid.rows - 2, 0));
  const int x1 = std::min(x0 + 1, grid.cols - 1);
  const int y1 = std::min(y0 + 1, grid.rows - 1);
  const double fx = std::clamp(gx - x0, 0.0, 1.0);
  const double fy = std::clamp(gy - y0, 0.0, 1.0);
  return (1 - fy) * ((1 - fx) * grid.at<double>(y0, x0) + fx * grid.at<double>(y0, x1)) +
         fy * ((1 - fx) * grid.at<double>(y1, x0) + fx * grid.at<double>(y1, x1));
}

}  // namespace

PhotometricFit fit_board_photometry(const cv::Mat& gray, const ExpectedBoard& expected, const PixelRays& rays,
                                    const SilhouetteOptions& options) {
  // The page box is the union of on-page board points.
  float x_lo = 1e30f, y_lo = 1e30f, x_hi = -1e30f, y_hi = -1e30f;
  for (int v = 0; v < gray.rows; ++v) {
    const auto* page = expected.on_page.ptr<std::uint8_t>(v);
    const auto* xy = rays.board_xy.ptr<cv::Vec2f>(v);
    for (int u = 0; u < gray.cols; ++u) {
      if (!page[u]) continue;
      x_lo = std::min(x_lo, xy[u][0]);
      x_hi = std::max(x_hi, xy[u][0]);
      y_lo = std::min(y_lo, xy[u][1]);
      y_hi = std::max(y_hi, xy[u][1]);
    }
  }
  PhotometricFit fit;
  fit.predicted = cv::Mat::zeros(gray.size(), CV_32FC1);
  fit.contrast = cv::Mat::zeros(gray.size(), CV_32FC1);
  if (x_hi < x_lo) return fit;  // no page in view

  const double cell = options.photometric_cell_mm;
  const int cols = std::max(1, static_cast<int>(std::ceil((x_hi - x_lo) / cell)));
  const int rows = std::max(1, static_cast<int>(std::ceil((y_hi - y_lo) / cell)));
  std::vector<std::vector<float>> paper(static_cast<std::size_t>(rows * cols)), ink(paper.size());
  std::vector<float> all_paper, all_ink;
  auto cell_of = [&](const cv::Vec2f& p, double& gx, double& gy) {
    gx = (p[0] - x_lo) / cell;
    gy = (p[1] - y_lo) / cell;
    const int c = std::clamp(static_cast<int>(gx), 0, cols - 1);
    const int r = std::clamp(static_cast<int>(gy), 0, rows - 1);
    return static_cast<std::size_t>(r * cols + c);
  };
  for (int v = 0; v < gray.rows; ++v) {
    const auto* page = expected.on_page.ptr<std::uint8_t>(v);
    const auto* e = expected.luminance.ptr<float>(v);
    const auto* g = gray.ptr<std::uint8_t>(v);
    const auto* xy = rays.board_xy.ptr<cv::Vec2f>(v);
    for (int u = 0; u < gray.cols; ++u) {
      if (!page[u]) continue;
      double gx, gy;
      const std::size_t index = cell_of(xy[u], gx, gy);
      if (e[u] >= kPaper) {
        paper[index].push_back(g[u]);
        all_paper.push_back(g[u]);
      } else if (e[u] <= kInk) {
        ink[index].push_back(g[u]);
        all_ink.push_back(g[u]);
      }
    }
  }
  cv::Mat white(rows, cols, CV_64FC1, cv::Scalar(0)), black(rows, cols, CV_64FC1, cv::Scalar(0));
  cv::Mat white_known = cv::Mat::zeros(rows, cols, CV_8UC1), black_known = cv::Mat::zeros(rows, cols, CV_8UC1);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      auto& p = paper[static_cast<std::size_t>(r * cols + c)];
      auto& k = ink[static_cast<std::size_t>(r * cols + c)];
      if (p.size() >= kMinSamples) {
        white.at<double>(r, c) = median(p);
        white_known.at<std::uint8_t>(r, c) = 1;
        ++fit.fitted_cells;
      }
      if (k.size() >= kMinSamples) {
        black.at<double>(r, c) = median(k);
        black_known.at<std::uint8_t>(r, c) = 1;
      }
    }
  }
  const double global_white = all_paper.empty() ? 255.0 : median(all_paper);
  const double global_black = all_ink.empty() ? 0.0 : median(all_ink);
  fill_missing(white, white_known, global_white);
  fill_missing(black, black_known, global_black);

  std::size_t page_pixels = 0;
  std::size_t explained = 0;
  for (int v = 0; v < gray.rows; ++v) {
    const auto* page = expected.on_page.ptr<std::uint8_t>(v);
    const auto* e = expected.luminance.ptr<float>(v);
    const auto* g = gray.ptr<std::uint8_t>(v);
    const auto* xy = rays.board_xy.ptr<cv::Vec2f>(v);
    auto* predicted = fit.predicted.ptr<float>(v);
    auto* contrast = fit.contrast.ptr<float>(v);
    for (int u = 0; u < gray.cols; ++u) {
      if (!page[u]) continue;
      double gx, gy;
      cell_of(xy[u], gx, gy);
      const double w = sample_grid(white, gx, gy);
      const double b = std::min(sample_grid(black, gx, gy), w);
      // A floor on the contrast keeps residuals meaningful on a washed-out or dark page.
      const double span = std::max(w - b, 8.0);
      predicted[u] = static_cast<float>(b + (w - b) * e[u]);
      contrast[u] = static_cast<float>(span);
      ++page_pixels;
      if (std::abs(g[u] - predicted[u]) < options.board_residual * span) ++explained;
    }
  }
  fit.explained_fraction = page_pixels ? static_cast<double>(explained) / page_pixels : 0.0;
  return fit;
}

}  // namespace ttool::mesh
