// A ray through a uniformly coloured tool (a saw blade's face) meets the table behind it, and the
// nearest other views see that table point through the same face: their colours agree and the table
// test calls the tool table. A table point seen where nothing can stand in front of it shows the
// table's own colours; a match that no such colour explains is not the table.
#include "table_colours.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ttool::mesh {

namespace {

constexpr int kBins = 16;       // per channel: 16 levels a bin
constexpr int kMinPixels = 200;  // fewer table pixels than this and the view cannot tell

int bin_of(const cv::Vec3f& c) {
  auto q = [](float x) { return std::clamp(static_cast<int>(x / (256.0f / kBins)), 0, kBins - 1); };
  return (q(c[0]) * kBins + q(c[1])) * kBins + q(c[2]);
}

}  // namespace

PlaneDisc table_near_the_page(const std::vector<cv::Mat>& verdicts, const std::vector<PixelRays>& rays) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (std::size_t i = 0; i < verdicts.size(); ++i)
    for (int v = 0; v < verdicts[i].rows; v += 4)
      for (int u = 0; u < verdicts[i].cols; u += 4) {
        if (verdicts[i].at<std::uint8_t>(v, u) == kOffPage) continue;
        const cv::Vec2f xy = rays[i].board_xy.at<cv::Vec2f>(v, u);
        lo = lo.cwiseMin(Eigen::Vector2d(xy[0], xy[1]));
        hi = hi.cwiseMax(Eigen::Vector2d(xy[0], xy[1]));
      }
  PlaneDisc disc;
  if (!(lo.x() <= hi.x())) return disc;
  disc.centre = 0.5 * (lo + hi);
  disc.radius_mm = (hi - lo).norm();
  return disc;
}

TableColours::TableColours(const cv::Mat& blurred, const cv::Mat& verdicts, const PixelRays& rays, const PlaneDisc& near) {
  std::vector<int> count(kBins * kBins * kBins, 0);
  int total = 0;
  for (int v = 0; v < blurred.rows; ++v) {
    const auto* colour = blurred.ptr<cv::Vec3f>(v);
    const auto* xy = rays.board_xy.ptr<cv::Vec2f>(v);
    const auto* inside = rays.in_volume.ptr<std::uint8_t>(v);
    const auto* verdict = verdicts.ptr<std::uint8_t>(v);
    for (int u = 0; u < blurred.cols; ++u) {
      if (inside[u] || verdict[u] != kOffPage || !std::isfinite(xy[u][0])) continue;
      if (std::hypot(xy[u][0] - near.centre.x(), xy[u][1] - near.centre.y()) > near.radius_mm) continue;
      ++count[static_cast<std::size_t>(bin_of(colour[u]))];
      ++total;
    }
  }
  known_ = total >= kMinPixels;
  seen_.assign(count.size(), 0);
  // A bin counts when it holds 1/2000 of the table (and 5 pixels): noise and the odd stray
  // reflection do not make a colour the table's. Each is grown by one bin, so that a colour at a
  // bin's edge matches its neighbour's.
  const int least = std::max(5, total / 2000);
  for (int b = 0; b < kBins; ++b)
    for (int g = 0; g < kBins; ++g)
      for (int r = 0; r < kBins; ++r) {
        if (count[static_cast<std::size_t>((b * kBins + g) * kBins + r)] < least) continue;
        for (int db = std::max(0, b - 1); db <= std::min(kBins - 1, b + 1); ++db)
          for (int dg = std::max(0, g - 1); dg <= std::min(kBins - 1, g + 1); ++dg)
            for (int dr = std::max(0, r - 1); dr <= std::min(kBins - 1, r + 1); ++dr)
              seen_[static_cast<std::size_t>((db * kBins + dg) * kBins + dr)] = 1;
      }
}

bool TableColours::table_like(const cv::Vec3f& bgr) const { return !known_ || seen_[static_cast<std::size_t>(bin_of(bgr))]; }

}  // namespace ttool::mesh
