// AprilTag corners on small, oblique, blurred and noisy views of a generated board, where the
// true corners are known exactly: both of AprilTag's corner modes must be sub-pixel, which is what
// lets ttool pick the reference configuration (refine_edges off) for real photos.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <opencv2/imgproc.hpp>
#include <random>

#include "board_fixtures.hpp"
#include "ttool/scale/board_print.hpp"
#include "ttool/scale/detect.hpp"

namespace {

using namespace ttool::scale;
using ttool::scale::test::spec_of;

struct View {
  cv::Mat image;
  cv::Matx33d raster_to_view;  // pixel centres, ttool convention, both sides
};

// The raster seen through a random homography: rendered 4x larger, then box-filtered down so
// edges are anti-aliased like a real sensor's, then blurred, dimmed and given noise.
View oblique_view(const BoardRaster& raster, std::mt19937& rng) {
  constexpr int kSuper = 4;
  const cv::Size size(640, 480);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double w = raster.image.cols, h = raster.image.rows;
  const double half_width = 150.0 + 60.0 * u(rng), tilt = 0.55 * u(rng), angle = 0.4 * u(rng);
  const double half_height = half_width * h / w;
  std::vector<cv::Point2f> from = {{0, 0}, {float(w - 1), 0}, {float(w - 1), float(h - 1)}, {0, float(h - 1)}};
  std::vector<cv::Point2f> to;
  for (int k = 0; k < 4; ++k) {
    const double x = (k == 1 || k == 2) ? 1.0 : -1.0, y = k >= 2 ? 1.0 : -1.0;
    // Foreshortening: one side shrinks, as when the board is seen from a low elevation.
    const double px = x * half_width * (1.0 + tilt * y), py = y * half_height * (1.0 - std::abs(tilt));
    to.push_back({float(320 + std::cos(angle) * px - std::sin(angle) * py + 4 * u(rng)),
                  float(240 + std::sin(angle) * px + std::cos(angle) * py + 4 * u(rng))});
  }
  const cv::Mat h_view = cv::getPerspectiveTransform(from, to);
  // From view pixel centres to super-sampled pixel centres: x_s = S (x + 0.5) - 0.5.
  const cv::Matx33d to_super(kSuper, 0, 0.5 * kSuper - 0.5, 0, kSuper, 0.5 * kSuper - 0.5, 0, 0, 1);
  const cv::Matx33d raster_to_view(h_view);
  cv::Mat super;
  cv::warpPerspective(raster.image, super, cv::Mat(to_super * raster_to_view), size * kSuper, cv::INTER_LINEAR,
                      cv::BORDER_CONSTANT, cv::Scalar(255));
  cv::Mat view;
  cv::resize(super, view, size, 0, 0, cv::INTER_AREA);
  cv::GaussianBlur(view, view, cv::Size(0, 0), 0.7);
  cv::Mat noisy(view.size(), CV_32F);
  cv::randn(noisy, 0.0, 2.0);
  cv::Mat value;
  view.convertTo(value, CV_32F, 0.7, 30.0);
  value += noisy;
  value.convertTo(view, CV_8U);
  return {view, raster_to_view};
}

Eigen::Vector2d apply(const cv::Matx33d& h, const Eigen::Vector2d& p) {
  const cv::Vec3d q = h * cv::Vec3d(p.x(), p.y(), 1.0);
  return {q[0] / q[2], q[1] / q[2]};
}

TEST(DetectAprilTag, ObliqueRenderedTagsGiveSubPixelCornersInBothCornerModes) {
  const Board board = make_board(spec_of(BoardLayout::AprilTagGrid, 3, 4, 30.0, 22.0));
  PrintOptions print;
  print.dpi = 100;
  print.margin_mm = 8;
  const BoardRaster raster = render_board_raster(board, print);
  std::map<int, Eigen::Vector3d> truth;
  for (const BoardPoint& c : board.all_corners()) truth[c.id] = c.position_mm;
  for (const bool refine_edges : {false, true}) {
    double sum = 0.0, worst = 0.0;
    int corners = 0, markers = 0;
    std::mt19937 views_rng(7);
    for (int v = 0; v < 8; ++v) {
      const View view = oblique_view(raster, views_rng);
      AprilTagOptions options;
      options.refine_edges = refine_edges;
      const auto detected = detect_apriltags(view.image, options);
      markers += static_cast<int>(detected.size());
      for (const CornerObservation& o : marker_corner_observations(detected)) {
        const auto it = truth.find(o.corner_id);
        ASSERT_NE(it, truth.end()) << "id " << o.corner_id;
        const double err = (o.pixel - apply(view.raster_to_view, raster.pixel_of(it->second))).norm();
        sum += err;
        worst = std::max(worst, err);
        ++corners;
      }
    }
    const double mean = sum / std::max(corners, 1);
    std::printf("[ measured ] refine_edges %s: %d tags in 8 oblique views, corner error mean %.3f px, max %.3f px\n",
                refine_edges ? "on " : "off", markers, mean, worst);
    EXPECT_GE(markers, 8 * 12 * 9 / 10);  // 12 tags a view; a very foreshortened one may be missed
    EXPECT_LT(mean, 0.15);
    EXPECT_LT(worst, 0.6);
  }
}

}  // namespace
