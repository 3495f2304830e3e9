// The page as the camera should see it. The print raster is far finer than a camera pixel on the
// board, so each pixel samples a pre-filtered level of a raster pyramid matched to its footprint,
// at 2 x 2 sub-pixel positions (a box filter, as the renderer's and a sensor's pixels integrate).
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "ttool/core/error.hpp"
#include "ttool/core/image_sampling.hpp"
#include "ttool/mesh/silhouette.hpp"

namespace ttool::mesh {

namespace {

struct RasterLevel {
  cv::Mat luminance;  // CV_32FC1, 0..1
  double pixels_per_mm = 0.0;
};

// Levels at halving resolutions from about 8 px/mm down to 1/4 px/mm (whatever the print's dpi).
std::vector<RasterLevel> raster_pyramid(const BoardAppearance& board) {
  cv::Mat base;
  board.gray.convertTo(base, CV_32FC1, 1.0 / 255.0);
  std::vector<RasterLevel> levels;
  double ppm = std::min(board.pixels_per_mm, 8.0);
  for (int i = 0; i < 6; ++i) {
    const double factor = ppm / board.pixels_per_mm;
    RasterLevel level;
    level.pixels_per_mm = ppm;
    if (factor >= 1.0) {
      level.luminance = base;
    } else {
      const cv::Size size(std::max(1, static_cast<int>(std::lround(base.cols * factor))),
                          std::max(1, static_cast<int>(std::lround(base.rows * factor))));
      cv::resize(base, level.luminance, size, 0, 0, cv::INTER_AREA);
      // The rounded size changes the scale slightly; keep the exact one for the mapping.
      level.pixels_per_mm = board.pixels_per_mm * static_cast<double>(size.width) / base.cols;
    }
    levels.push_back(std::move(level));
    ppm *= 0.5;
  }
  return levels;
}

bool finite(const cv::Vec2f& p) { return std::isfinite(p[0]) && std::isfinite(p[1]); }

}  // namespace

ExpectedBoard expected_board(const BoardAppearance& board, const PixelRays& rays) {
  if (board.gray.empty() || board.gray.type() != CV_8UC1 || !(board.pixels_per_mm > 0.0)) {
    throw Error("The board appearance has no 8-bit grey raster or no scale; fill it from the board's print raster "
                "(scale::render_board_raster) before segmenting.");
  }
  const std::vector<RasterLevel> levels = raster_pyramid(board);
  const cv::Mat& xy = rays.board_xy;
  ExpectedBoard expected;
  expected.luminance = cv::Mat::zeros(xy.size(), CV_32FC1);
  expected.on_page = cv::Mat::zeros(xy.size(), CV_8UC1);
  for (int v = 0; v < xy.rows; ++v) {
    const auto* row = xy.ptr<cv::Vec2f>(v);
    const auto* next_row = xy.ptr<cv::Vec2f>(std::min(v + 1, xy.rows - 1));
    const auto* prev_row = xy.ptr<cv::Vec2f>(std::max(v - 1, 0));
    auto* out = expected.luminance.ptr<float>(v);
    auto* page = expected.on_page.ptr<std::uint8_t>(v);
    for (int u = 0; u < xy.cols; ++u) {
      const cv::Vec2f p = row[u];
      if (!finite(p) || !board.page_mm.contains(Eigen::Vector2d(p[0], p[1]))) continue;
      // Jacobian of the board point per image pixel, by central differences where both neighbours exist.
      const cv::Vec2f right = row[std::min(u + 1, xy.cols - 1)];
      const cv::Vec2f left = row[std::max(u - 1, 0)];
      const cv::Vec2f down = next_row[u];
      const cv::Vec2f up = prev_row[u];
      cv::Vec2f du(0, 0), dv(0, 0);
      if (finite(right) && finite(left)) du = (right - left) * (u > 0 && u + 1 < xy.cols ? 0.5f : 1.0f);
      if (finite(down) && finite(up)) dv = (down - up) * (v > 0 && v + 1 < xy.rows ? 0.5f : 1.0f);
      const double footprint_mm = std::max(cv::norm(du), cv::norm(dv));
      // The level whose texel is about half a sub-sample step: fine enough, no aliasing.
      std::size_t level = 0;
      while (level + 1 < levels.size() && 1.0 / levels[level + 1].pixels_per_mm <= 0.25 * footprint_mm) ++level;
      const RasterLevel& raster = levels[level];
      const double scale = raster.pixels_per_mm / board.pixels_per_mm;
      double sum = 0.0;
      for (const float su : {-0.25f, 0.25f}) {
        for (const float sv : {-0.25f, 0.25f}) {
          const cv::Vec2f q = p + su * du + sv * dv;
          // Raster pixel centres: full-resolution coordinate c maps to (c + 0.5) * scale - 0.5.
          const double x = (board.origin_px.x() + q[0] * board.pixels_per_mm + 0.5) * scale - 0.5;
          const double y = (board.origin_px.y() + q[1] * board.pixels_per_mm + 0.5) * scale - 0.5;
          sum += static_cast<float>(sample_bilinear(raster.luminance, x, y));
        }
      }
      out[u] = static_cast<float>(sum * 0.25);
      page[u] = 255;
    }
  }
  return expected;
}

}  // namespace ttool::mesh
