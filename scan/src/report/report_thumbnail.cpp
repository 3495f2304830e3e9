#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ttool/core/error.hpp"
#include "ttool/scan/scan_report.hpp"

namespace ttool::scan::report {

cv::Mat mask_thumbnail(const ReportView& view, const ThumbnailOptions& options) {
  if (options.width < 16) {
    throw Error(fmt::format("report: a thumbnail width of {} px is too small; use at least 16.", options.width));
  }
  const cv::Mat photo = cv::imread(view.image.string(), cv::IMREAD_COLOR);
  if (photo.empty()) {
    throw Error(fmt::format("report: cannot read the photo {} of view {}; check that the file exists and is an image.",
                            view.image.string(), view.name));
  }
  if (!view.mask.empty() && (view.mask.size() != photo.size() || view.mask.type() != CV_8UC1)) {
    throw Error(fmt::format("report: the mask of {} is {}x{} (type {}) but the photo is {}x{}; give an 8-bit "
                            "single-channel mask of the photo's size.",
                            view.image.string(), view.mask.cols, view.mask.rows, view.mask.type(), photo.cols,
                            photo.rows));
  }
  const double factor = static_cast<double>(options.width) / photo.cols;
  const int height = std::max(1, static_cast<int>(std::lround(photo.rows * factor)));
  cv::Mat thumb;
  // INTER_AREA averages the photo's pixels: no aliasing on a 5x reduction.
  cv::resize(photo, thumb, cv::Size(options.width, height), 0, 0, cv::INTER_AREA);
  if (view.mask.empty()) return thumb;

  cv::Mat small_mask;
  // The mask is resized by area too, then thresholded at half, so thin parts survive as they
  // would in the photo instead of vanishing between nearest-neighbour samples.
  cv::resize(view.mask > 0, small_mask, thumb.size(), 0, 0, cv::INTER_AREA);
  small_mask = small_mask >= 128;

  cv::Mat tinted(thumb.size(), thumb.type(), options.tint_bgr);
  cv::Mat blended;
  cv::addWeighted(thumb, 1.0 - options.tint_alpha, tinted, options.tint_alpha, 0.0, blended);
  blended.copyTo(thumb, small_mask);

  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(small_mask, contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
  cv::drawContours(thumb, contours, -1, options.contour_bgr, 1, cv::LINE_8);
  return thumb;
}

}  // namespace ttool::scan::report
