#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "aruco_dictionary.hpp"
#include "detect_grey.hpp"
#include "ttool/core/error.hpp"
#include "ttool/scale/detect.hpp"

namespace ttool::scale {

namespace {

// Keeps the markers that belong to the board, each id once: a repeated id means one of them is a
// false detection, and nothing tells which.
std::vector<MarkerDetection> board_markers(const std::vector<MarkerDetection>& all, const Board& board) {
  std::map<int, int> count;
  for (const MarkerDetection& m : all) ++count[m.id];
  std::vector<MarkerDetection> kept;
  for (const MarkerDetection& m : all) {
    if (count[m.id] == 1 && board.find_marker(m.id)) kept.push_back(m);
  }
  return kept;
}

// Bilinear grey level at a pixel (ttool convention: pixel centres on integers).
double grey_at(const cv::Mat& grey, double x, double y) {
  const int x0 = std::clamp(static_cast<int>(std::floor(x)), 0, grey.cols - 2);
  const int y0 = std::clamp(static_cast<int>(std::floor(y)), 0, grey.rows - 2);
  const double fx = std::clamp(x - x0, 0.0, 1.0), fy = std::clamp(y - y0, 0.0, 1.0);
  const auto g = [&](int xx, int yy) { return static_cast<double>(grey.at<std::uint8_t>(yy, xx)); };
  return (1 - fy) * ((1 - fx) * g(x0, y0) + fx * g(x0 + 1, y0)) + fy * ((1 - fx) * g(x0, y0 + 1) + fx * g(x0 + 1, y0 + 1));
}

// A chessboard corner is an X-junction: on a small circle around it the grey level alternates
// light/dark four times and is point-symmetric (the same at opposite angles). A corner half hidden
// by the tool or its stand, or one locked onto a shadow edge, is neither, and cornerSubPix would
// still have put it somewhere a few pixels off.
bool is_x_junction(const cv::Mat& grey, const cv::Point2f& corner, double radius) {
  constexpr int kSamples = 32;
  if (corner.x - radius < 0 || corner.y - radius < 0 || corner.x + radius > grey.cols - 1 ||
      corner.y + radius > grey.rows - 1) {
    return false;
  }
  std::array<double, kSamples> ring{};
  for (int k = 0; k < kSamples; ++k) {
    const double a = 2.0 * 3.14159265358979323846 * k / kSamples;
    ring[static_cast<std::size_t>(k)] = grey_at(grey, corner.x + radius * std::cos(a), corner.y + radius * std::sin(a));
  }
  const auto [lo, hi] = std::minmax_element(ring.begin(), ring.end());
  const double contrast = *hi - *lo;
  if (contrast < 25.0) return false;
  const double mid = 0.5 * (*hi + *lo);
  int transitions = 0;
  double asymmetry = 0.0;
  for (int k = 0; k < kSamples; ++k) {
    const double a = ring[static_cast<std::size_t>(k)], b = ring[static_cast<std::size_t>((k + 1) % kSamples)];
    if ((a > mid) != (b > mid)) ++transitions;
    asymmetry += std::abs(a - ring[static_cast<std::size_t>((k + kSamples / 2) % kSamples)]) / kSamples;
  }
  return transitions == 4 && asymmetry < 0.25 * contrast;
}

std::vector<CornerObservation> charuco_corners(const cv::Mat& grey, const Board& board,
                                               const std::vector<MarkerDetection>& markers, int min_markers) {
  if (markers.empty()) return {};
  const BoardSpec& s = board.spec;
  // Interpolation works in the board's own units through local homographies; nominal mm do.
  const auto cv_board = cv::aruco::CharucoBoard::create(s.cols, s.rows, static_cast<float>(s.square_mm),
                                                        static_cast<float>(s.marker_mm),
                                                        detail::aruco_dictionary(s.dictionary));
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  for (const MarkerDetection& m : markers) {
    std::vector<cv::Point2f> quad;
    for (const auto& c : m.corners) quad.emplace_back(static_cast<float>(c.x()), static_cast<float>(c.y()));
    corners.push_back(quad);
    ids.push_back(m.id);
  }
  std::vector<cv::Point2f> chess;
  std::vector<int> chess_ids;
  cv::aruco::interpolateCornersCharuco(corners, ids, grey, cv_board, chess, chess_ids, cv::noArray(), cv::noArray(),
                                       std::max(1, min_markers));
  // OpenCV 4.6 hands cornerSubPix its estimate minus (0.5, 0.5), adds the half pixel back to the
  // refined corner, and stops refining at 0.1 px steps. So the corners are refined again here from
  // OpenCV's output minus the half pixel, to 0.001 px, with OpenCV's window rule (the distance to
  // the nearest marker corner less 2 px, at most 10) so the window never reaches a marker.
  std::vector<CornerObservation> out;
  for (std::size_t i = 0; i < chess_ids.size(); ++i) {
    const cv::Point2f start = chess[i] - cv::Point2f(0.5f, 0.5f);
    double nearest = 1e9;
    for (const auto& quad : corners) {
      for (const cv::Point2f& c : quad) nearest = std::min(nearest, static_cast<double>(cv::norm(c - start)));
    }
    const int window = std::clamp(static_cast<int>(nearest - 2.0), 1, 10);
    std::vector<cv::Point2f> point{start};
    cv::cornerSubPix(grey, point, cv::Size(window, window), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-3));
    // A corner that wanders off its estimate has locked onto something else: keep the estimate's id
    // only when refinement stayed within the window.
    if (cv::norm(point[0] - start) > window) continue;
    if (!is_x_junction(grey, point[0], std::clamp(0.6 * window, 2.0, 4.0))) continue;
    out.push_back({chess_ids[i], {point[0].x, point[0].y}});
  }
  return out;
}

}  // namespace

BoardDetection detect_board(const cv::Mat& image, const Board& board, const BoardDetectionOptions& options) {
  const cv::Mat grey = detail::grey_u8(image);
  BoardDetection detection;
  if (board.spec.layout == BoardLayout::Charuco) {
    detection.markers = board_markers(detect_aruco_markers(grey, board.spec.dictionary), board);
    detection.corners = charuco_corners(grey, board, detection.markers, options.charuco_min_markers);
  } else {
    detection.markers = board_markers(detect_apriltags(grey, options.apriltag), board);
  }
  detection.chessboard_corners = static_cast<int>(detection.corners.size());
  if (board.spec.layout == BoardLayout::AprilTagGrid || options.charuco_marker_corners) {
    for (const CornerObservation& c : marker_corner_observations(detection.markers)) detection.corners.push_back(c);
  }
  std::sort(detection.corners.begin(), detection.corners.end(),
            [](const CornerObservation& a, const CornerObservation& b) { return a.corner_id < b.corner_id; });
  return detection;
}

BoardDetection detect_board_in_file(const std::filesystem::path& path, const Board& board,
                                    const BoardDetectionOptions& options) {
  const cv::Mat image = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
  if (image.empty()) {
    throw Error(fmt::format("cannot read the image {}; give a JPEG or PNG photo that exists.", path.string()));
  }
  return detect_board(image, board, options);
}

}  // namespace ttool::scale
