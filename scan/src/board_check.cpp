#include "ttool/scan/board_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>

#include "ttool/core/error.hpp"
#include "ttool/scale/marker_codes.hpp"

namespace ttool::scan {

namespace {

std::vector<scale::MarkerDetection> all_markers(const cv::Mat& grey, const scale::Board& board,
                                                const BoardCheckOptions& options) {
  if (scale::is_apriltag_dictionary(board.spec.dictionary)) return scale::detect_apriltags(grey, options.detection.apriltag);
  return scale::detect_aruco_markers(grey, board.spec.dictionary);
}

// Which dictionary family the photos show, when it is not the board's: the largest dictionary of
// each family holds the smaller ones' markers under the same ids.
std::string other_family_seen(const std::filesystem::path& dir, const std::vector<std::string>& names,
                              const scale::Board& board) {
  const char* families[] = {"DICT_4X4_1000", "DICT_5X5_1000", "DICT_6X6_1000", "DICT_7X7_1000", "DICT_ARUCO_ORIGINAL",
                            "tag36h11"};
  const std::size_t probe = std::min<std::size_t>(names.size(), 5);
  for (const char* family : families) {
    if (family == board.spec.dictionary) continue;
    for (std::size_t i = 0; i < probe; ++i) {
      const cv::Mat grey = cv::imread((dir / names[i]).string(), cv::IMREAD_GRAYSCALE);
      if (grey.empty()) continue;
      const auto found = scale::is_apriltag_dictionary(family) ? scale::detect_apriltags(grey)
                                                                 : scale::detect_aruco_markers(grey, family);
      if (found.size() >= 2) return family;
    }
  }
  return {};
}

// Median over marker groups of the homography residual relative to the marker's side.
void layout_residuals(const scale::BoardDetection& detection, const scale::Board& board, std::vector<double>& out) {
  const auto& markers = detection.markers;
  if (markers.size() < 3) return;
  std::vector<cv::Point2d> centres;
  for (const auto& m : markers) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (const auto& p : m.corners) c += p / 4.0;
    centres.emplace_back(c.x(), c.y());
  }
  for (std::size_t i = 0; i < markers.size(); ++i) {
    std::vector<std::size_t> order(markers.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return cv::norm(centres[a] - centres[i]) < cv::norm(centres[b] - centres[i]);
    });
    order.resize(std::min<std::size_t>(order.size(), 5));
    std::vector<cv::Point2d> board_xy, pixels;
    for (std::size_t k : order) {
      const scale::BoardMarker* bm = board.find_marker(markers[k].id);
      if (!bm) continue;
      for (int c = 0; c < 4; ++c) {
        board_xy.emplace_back(bm->corners_mm[c].x(), bm->corners_mm[c].y());
        pixels.emplace_back(markers[k].corners[c].x(), markers[k].corners[c].y());
      }
    }
    if (board_xy.size() < 12) continue;
    const cv::Mat H = cv::findHomography(board_xy, pixels, 0);
    if (H.empty()) continue;
    std::vector<cv::Point2d> mapped;
    cv::perspectiveTransform(board_xy, mapped, H);
    double sum = 0.0;
    for (std::size_t k = 0; k < mapped.size(); ++k) sum += std::pow(cv::norm(mapped[k] - pixels[k]), 2);
    const double rms = std::sqrt(sum / static_cast<double>(mapped.size()));
    double side = 0.0;
    for (int c = 0; c < 4; ++c) side += (markers[i].corners[c] - markers[i].corners[(c + 1) % 4]).norm() / 4.0;
    if (side > 0.0) out.push_back(rms / side);
  }
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

BoardCheck check_board_in_photos(const std::filesystem::path& dir, const std::vector<std::string>& names,
                                 const scale::Board& board, const std::string& source,
                                 const BoardCheckOptions& options) {
  BoardCheck check;
  std::set<int> foreign_ids;
  std::vector<double> residuals;
  for (const auto& name : names) {
    const cv::Mat grey = cv::imread((dir / name).string(), cv::IMREAD_GRAYSCALE);
    if (grey.empty()) throw Error(fmt::format("cannot read the photo {}; it was readable a moment ago, so check the disk.", (dir / name).string()));
    scale::BoardDetection d = scale::detect_board(grey, board, options.detection);
    for (const auto& m : all_markers(grey, board, options)) {
      if (!board.find_marker(m.id)) {
        ++check.foreign_markers_seen;
        foreign_ids.insert(m.id);
      }
    }
    check.markers_seen += static_cast<int>(d.markers.size());
    if (!d.markers.empty()) ++check.photos_with_markers;
    layout_residuals(d, board, residuals);
    check.detections.emplace(name, std::move(d));
  }
  check.layout_groups = static_cast<int>(residuals.size());
  check.layout_residual = median(residuals);
  const std::string dict = board.spec.dictionary;
  const int board_ids = static_cast<int>(board.markers.size());
  if (check.markers_seen == 0 && check.foreign_markers_seen == 0) {
    const std::string other = other_family_seen(dir, names, board);
    if (!other.empty()) {
      throw Error(fmt::format("{} describes a board of {} markers, but the photos show markers of the {} family; use "
                              "the board.yaml written with the printed board (ttool board --dict ...).",
                              source, dict, other.rfind("DICT_", 0) == 0 ? other.substr(0, 8) : other));
    }
    throw Error(fmt::format("no marker of the board in {} ({} markers) was found in any of the {} photos in {}; make "
                            "sure the printed board is in view, sharp and without glare, and that {} is the file "
                            "written with it.",
                            source, dict, names.size(), dir.string(), source));
  }
  if (check.foreign_markers_seen > check.markers_seen) {
    throw Error(fmt::format("{} does not match the printed board: most markers seen ({} of {}) have ids the board does "
                            "not hold (it has ids 0 to {}; seen e.g. {}), so the print has more rows or columns; "
                            "use the board.yaml written with the printed board.",
                            source, check.foreign_markers_seen, check.foreign_markers_seen + check.markers_seen,
                            board_ids - 1, *foreign_ids.rbegin()));
  }
  if (check.layout_groups > 0 && check.layout_residual > options.max_layout_residual) {
    throw Error(fmt::format("{} does not match the printed board: the markers do not sit where it puts them (median "
                            "misfit {:.0f} % of a marker's side over {} groups of neighbouring markers, at most {:.0f} "
                            "% is expected), so the print has another marker-to-square ratio or another number of "
                            "rows or columns; use the board.yaml written with the printed board.",
                            source, 100.0 * check.layout_residual, check.layout_groups,
                            100.0 * options.max_layout_residual));
  }
  return check;
}

}  // namespace ttool::scan
