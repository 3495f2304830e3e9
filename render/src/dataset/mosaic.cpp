#include "mosaic.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <set>
#include <string>

#include "ttool/core/error.hpp"

namespace ttool::render::dataset {
namespace {

constexpr int kGap = 2;
const cv::Scalar kBackground(24, 24, 24);

// RGB, bright and far apart, cycled by obj_id.
cv::Scalar colour_of(int obj_id) {
  static const int palette[][3] = {{255, 64, 64}, {64, 220, 64},  {64, 160, 255}, {255, 200, 0},
                                   {255, 64, 255}, {0, 230, 230}, {255, 140, 40}, {180, 120, 255}};
  const auto& c = palette[static_cast<std::size_t>(std::max(obj_id - 1, 0)) % 8];
  return cv::Scalar(c[0], c[1], c[2]);
}

void draw_label(cv::Mat& canvas, const std::string& text, cv::Point origin, const cv::Scalar& colour) {
  // A dark copy one pixel down-right keeps the text readable on bright metal.
  cv::putText(canvas, text, origin + cv::Point(1, 1), cv::FONT_HERSHEY_SIMPLEX, 0.38, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(canvas, text, origin, cv::FONT_HERSHEY_SIMPLEX, 0.38, colour, 1, cv::LINE_AA);
}

}  // namespace

Image8 make_thumbnail(const DatasetFrame& frame) {
  const int w = frame.render.width;
  const int h = frame.render.height;
  cv::Mat canvas(kThumbnailHeight, kThumbnailWidth, CV_8UC3, kBackground);
  const double scale = std::min(static_cast<double>(kThumbnailWidth) / w, static_cast<double>(kThumbnailHeight) / h);
  const int tw = std::clamp(static_cast<int>(std::lround(w * scale)), 1, kThumbnailWidth);
  const int th = std::clamp(static_cast<int>(std::lround(h * scale)), 1, kThumbnailHeight);
  const cv::Rect target((kThumbnailWidth - tw) / 2, (kThumbnailHeight - th) / 2, tw, th);
  const cv::Mat rgb(h, w, CV_8UC3, const_cast<std::uint8_t*>(frame.rgb8.data()));
  cv::Mat small;
  cv::resize(rgb, small, target.size(), 0, 0, cv::INTER_AREA);
  cv::Mat view = canvas(target);
  small.copyTo(view);

  for (const FrameInstance& instance : frame.instances) {
    const std::vector<std::uint8_t> visible = frame.render.visible_mask(instance.instance_id);
    cv::Mat mask(h, w, CV_8UC1);
    for (std::size_t i = 0; i < visible.size(); ++i) mask.data[i] = visible[i] ? 255 : 0;
    cv::Mat small_mask;
    cv::resize(mask, small_mask, target.size(), 0, 0, cv::INTER_AREA);
    cv::threshold(small_mask, small_mask, 127, 255, cv::THRESH_BINARY);
    cv::Mat inner;
    cv::erode(small_mask, inner, cv::Mat(), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
    const cv::Mat outline = small_mask - inner;
    view.setTo(colour_of(instance.obj_id), outline);
  }

  std::set<std::pair<int, std::string>> tools;
  for (const FrameInstance& instance : frame.instances) tools.emplace(instance.obj_id, instance.tool_id);
  int line = 0;
  for (const auto& [obj_id, tool_id] : tools) draw_label(canvas, tool_id, {4, 13 + 13 * line++}, colour_of(obj_id));
  draw_label(canvas, fmt::format("scene {} image {}{}", frame.scene_id, frame.image_id, frame.is_validation ? " val" : ""),
             {4, kThumbnailHeight - 5}, cv::Scalar(200, 200, 200));

  Image8 image;
  image.width = kThumbnailWidth;
  image.height = kThumbnailHeight;
  image.channels = 3;
  image.pixels.assign(canvas.data, canvas.data + canvas.total() * 3);
  return image;
}

std::vector<std::size_t> mosaic_picks(std::size_t count) {
  std::vector<std::size_t> picks;
  const std::size_t n = std::min(count, kMosaicMaxImages);
  for (std::size_t i = 0; i < n; ++i) picks.push_back(i * count / n);
  return picks;
}

Image8 tile_mosaic(const std::vector<Image8>& thumbnails) {
  const int n = static_cast<int>(thumbnails.size());
  const int columns = std::max(1, std::min(n, kMosaicColumns));
  const int rows = std::max(1, (n + columns - 1) / columns);
  cv::Mat sheet(kGap + rows * (kThumbnailHeight + kGap), kGap + columns * (kThumbnailWidth + kGap), CV_8UC3,
                cv::Scalar(0, 0, 0));
  for (int i = 0; i < n; ++i) {
    const Image8& t = thumbnails[static_cast<std::size_t>(i)];
    if (t.width != kThumbnailWidth || t.height != kThumbnailHeight || t.channels != 3) {
      throw Error(fmt::format("a frame thumbnail is {}×{}×{} instead of {}×{}×3; delete OUT/records and render again.",
                              t.width, t.height, t.channels, kThumbnailWidth, kThumbnailHeight));
    }
    const cv::Mat tile(t.height, t.width, CV_8UC3, const_cast<std::uint8_t*>(t.pixels.data()));
    const int x = kGap + (i % columns) * (kThumbnailWidth + kGap);
    const int y = kGap + (i / columns) * (kThumbnailHeight + kGap);
    tile.copyTo(sheet(cv::Rect(x, y, t.width, t.height)));
  }
  Image8 image;
  image.width = sheet.cols;
  image.height = sheet.rows;
  image.channels = 3;
  image.pixels.assign(sheet.data, sheet.data + sheet.total() * 3);
  return image;
}

}  // namespace ttool::render::dataset
