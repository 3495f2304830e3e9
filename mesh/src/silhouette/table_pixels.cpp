// The table beyond the page, recognised by the views themselves: a table point looks alike from
// every camera that sees it, while a ray blocked by the tool shows the tool, whose colour differs
// from the table colour the other views see at the point behind it. A shadow on plain paper is the
// same case on the page: the board cannot tell it from a dark object, the other views can.
#include <tbb/parallel_for.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include "table_colours.hpp"
#include "ttool/mesh/silhouette.hpp"

namespace ttool::mesh {

namespace {

cv::Vec3f bilinear(const cv::Mat& image, double x, double y) {
  const int x0 = std::clamp(static_cast<int>(std::floor(x)), 0, image.cols - 2);
  const int y0 = std::clamp(static_cast<int>(std::floor(y)), 0, image.rows - 2);
  const float fx = static_cast<float>(std::clamp(x - x0, 0.0, 1.0));
  const float fy = static_cast<float>(std::clamp(y - y0, 0.0, 1.0));
  const auto* r0 = image.ptr<cv::Vec3f>(y0);
  const auto* r1 = image.ptr<cv::Vec3f>(y0 + 1);
  return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
}

// The `count` views whose camera centres are nearest to view `self`'s, nearest first.
std::vector<std::size_t> nearest_views(const std::vector<SilhouetteView>& views, std::size_t self, int count) {
  std::vector<std::size_t> order(views.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const Eigen::Vector3d centre = views[self].camera_from_world.inverse().translation();
  auto distance = [&](std::size_t i) { return (views[i].camera_from_world.inverse().translation() - centre).norm(); };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return distance(a) < distance(b); });
  order.erase(std::remove(order.begin(), order.end(), self), order.end());
  if (static_cast<int>(order.size()) > count) order.resize(static_cast<std::size_t>(std::max(count, 0)));
  return order;
}

}  // namespace

void mark_table_pixels(const std::vector<SilhouetteView>& views, const std::vector<PixelRays>& rays,
                       std::vector<cv::Mat>& verdicts, const SilhouetteOptions& options,
                       const std::vector<cv::Mat>& support) {
  if (views.size() < 2) return;
  std::vector<cv::Mat> blurred(views.size());
  tbb::parallel_for(std::size_t{0}, views.size(), [&](std::size_t i) {
    cv::Mat image;
    views[i].bgr.convertTo(image, CV_32FC3);
    cv::GaussianBlur(image, blurred[i], cv::Size(), options.table_blur_px);
  });
  const PlaneDisc near_table = table_near_the_page(verdicts, rays);
  std::vector<cv::Mat> marked(views.size());
  tbb::parallel_for(std::size_t{0}, views.size(), [&](std::size_t a) {
    const std::vector<std::size_t> others = nearest_views(views, a, options.table_views);
    cv::Mat out = verdicts[a].clone();
    std::optional<TableColours> table_colours;
    if (options.learn_table_colours) table_colours.emplace(blurred[a], verdicts[a], rays[a], near_table);
    for (int v = 0; v < out.rows; ++v) {
      const auto* xy = rays[a].board_xy.ptr<cv::Vec2f>(v);
      const auto* inside = rays[a].in_volume.ptr<std::uint8_t>(v);
      const auto* colour = blurred[a].ptr<cv::Vec3f>(v);
      auto* verdict = out.ptr<std::uint8_t>(v);
      const std::uint8_t* contested = support.empty() ? nullptr : support[a].ptr<std::uint8_t>(v);
      for (int u = 0; u < out.cols; ++u) {
        // Outside the volume's projection nothing can be object anyway.
        const bool off_page = verdict[u] == kOffPage;
        if ((!off_page && verdict[u] != kDarker) || !inside[u] || !std::isfinite(xy[u][0])) continue;
        // A colour the table never shows here is no table, whatever the other views agree on.
        if (off_page && table_colours && !table_colours->table_like(colour[u])) continue;
        const Eigen::Vector3d point(xy[u][0], xy[u][1], 0.0);
        // Where the page-seen support says the ray may be blocked, only a closer match is table:
        // a match within the plain tolerance leaves it to GrabCut (kTableColoured).
        const bool disputed = off_page && contested && contested[u];
        int agreeing = 0, closely = 0;
        for (const std::size_t b : others) {
          const Eigen::Vector3d p_cam = views[b].camera_from_world * point;
          if (p_cam.z() <= 0.0) continue;
          const auto q = views[b].camera.project(p_cam);
          if (!q || q->x() < 0.0 || q->y() < 0.0 || q->x() > views[b].bgr.cols - 1.0 || q->y() > views[b].bgr.rows - 1.0) continue;
          // A shadow's other view must not see an object there: a dark tool face can match a shadow's grey.
          if (!off_page && verdicts[b].at<std::uint8_t>(static_cast<int>(std::lround(q->y())),
                                                        static_cast<int>(std::lround(q->x()))) == kObject) {
            continue;
          }
          const cv::Vec3f difference = bilinear(blurred[b], q->x(), q->y()) - colour[u];
          const float largest = std::max({std::abs(difference[0]), std::abs(difference[1]), std::abs(difference[2])});
          if (largest <= options.table_colour_tolerance) ++agreeing;
          if (largest <= options.disputed_table_tolerance) ++closely;
          if ((disputed ? closely : agreeing) >= options.table_min_agreeing_views) break;
        }
        if (agreeing < options.table_min_agreeing_views) continue;
        if (!off_page) {
          verdict[u] = kShadow;
        } else {
          verdict[u] = !disputed || closely >= options.table_min_agreeing_views ? kTable : kTableColoured;
        }
      }
    }
    marked[a] = out;
  });
  verdicts = marked;
}

}  // namespace ttool::mesh
