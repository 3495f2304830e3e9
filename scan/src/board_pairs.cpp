#include "ttool/scan/board_pairs.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <optional>
#include <set>
#include <unordered_map>

namespace ttool::scan {

namespace {

std::optional<BoardView> pose_from_corners(const scale::BoardDetection& detection,
                                           const std::unordered_map<int, Eigen::Vector3d>& board_xyz,
                                           const Camera& camera,
                                           const BoardViewOptions& options, std::string& why) {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> normalised;
  std::vector<Eigen::Vector2d> pixels;
  for (const BoardCorrespondence& c : board_correspondences(detection, board_xyz)) {
    const auto ray = camera.unproject(c.pixel);
    if (!ray || ray->z() < 1e-6) continue;
    object.emplace_back(c.board_mm.x(), c.board_mm.y(), c.board_mm.z());
    normalised.emplace_back(ray->x() / ray->z(), ray->y() / ray->z());
    pixels.push_back(c.pixel);
  }
  if (static_cast<int>(object.size()) < std::max(options.min_corners, 4)) {
    why = fmt::format("{} board corners", object.size());
    return std::nullopt;
  }
  cv::Mat rvec, tvec;
  // The rays are already undistorted, so the camera is the identity; IPPE is exact for a plane.
  if (!cv::solvePnP(object, normalised, cv::Mat::eye(3, 3, CV_64F), cv::Mat(), rvec, tvec, false, cv::SOLVEPNP_IPPE)) {
    why = "no pose fits its corners";
    return std::nullopt;
  }
  cv::Mat R_cv;
  cv::Rodrigues(rvec, R_cv);
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  for (int r = 0; r < 3; ++r) {
    t(r) = tvec.at<double>(r);
    for (int c = 0; c < 3; ++c) R(r, c) = R_cv.at<double>(r, c);
  }
  double sum = 0.0;
  for (std::size_t k = 0; k < object.size(); ++k) {
    const Eigen::Vector3d p = R * Eigen::Vector3d(object[k].x, object[k].y, object[k].z) + t;
    const auto px = camera.project(p);
    if (!px) {
      why = "a corner falls behind the camera";
      return std::nullopt;
    }
    sum += (*px - pixels[k]).squaredNorm();
  }
  BoardView view;
  view.corners = static_cast<int>(object.size());
  view.rms_px = std::sqrt(sum / static_cast<double>(object.size()));
  if (!(view.rms_px <= options.max_rms_px)) {
    why = fmt::format("corners off the pose by {:.1f} px RMS", view.rms_px);
    return std::nullopt;
  }
  view.centre_mm = -R.transpose() * t;
  view.axis = R.transpose().col(2);
  view.camera_from_board.linear() = R;
  view.camera_from_board.translation() = t;
  return view;
}

// The point nearest all optical axes in the least-squares sense: where the photographer aimed.
Eigen::Vector3d common_look_at(const std::vector<const BoardView*>& views) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const BoardView* v : views) {
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - v->axis * v->axis.transpose();
    A += P;
    b += P * v->centre_mm;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(A);
  if (eig.eigenvalues()(0) > 1e-3 * static_cast<double>(views.size())) return A.ldlt().solve(b);
  // Parallel axes (one photo, or a pure translation): where they meet the board plane instead.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const BoardView* v : views) {
    const double s = std::abs(v->axis.z()) > 1e-9 ? -v->centre_mm.z() / v->axis.z() : 0.0;
    mean += (v->centre_mm + s * v->axis) / static_cast<double>(views.size());
  }
  return mean;
}

}  // namespace

// The chessboard corners and the marker corners: a tool standing on the board hides most of
// its chessboard (a 190 mm blade leaves 4-7 corners a photo), and the markers' 1-px blur bias,
// which matters for the scale, does not matter for placing a camera.
std::vector<BoardCorrespondence> board_correspondences(const scale::BoardDetection& detection,
                                                       const std::unordered_map<int, Eigen::Vector3d>& board_xyz) {
  std::vector<BoardCorrespondence> out;
  std::set<int> used;
  for (const auto& c : detection.corners) {
    const auto at = board_xyz.find(c.corner_id);
    if (at == board_xyz.end()) continue;
    out.push_back({at->second, c.pixel});
    used.insert(c.corner_id);
  }
  for (const auto& m : detection.markers) {
    for (int k = 0; k < 4; ++k) {
      const int id = scale::marker_corner_id(m.id, k);
      const auto at = board_xyz.find(id);
      if (at != board_xyz.end() && !used.count(id)) out.push_back({at->second, m.corners[k]});
    }
  }
  return out;
}

std::unordered_map<int, Eigen::Vector3d> board_corner_positions(const scale::Board& board) {
  std::unordered_map<int, Eigen::Vector3d> board_xyz;
  for (const auto& p : board.all_corners()) board_xyz.emplace(p.id, p.position_mm);
  return board_xyz;
}

std::map<std::string, BoardView> board_views(const std::map<std::string, scale::BoardDetection>& detections,
                                             const scale::Board& board, const Camera& camera,
                                             const BoardViewOptions& options,
                                             std::map<std::string, std::string>* not_placed) {
  const auto board_xyz = board_corner_positions(board);
  std::map<std::string, BoardView> views;
  for (const auto& [name, detection] : detections) {
    std::string why;
    if (auto view = pose_from_corners(detection, board_xyz, camera, options, why))
      views.emplace(name, *view);
    else if (not_placed)
      (*not_placed)[name] = why;
  }
  return views;
}

PairPlan plan_pairs(const std::vector<std::string>& names, const std::map<std::string, BoardView>& views,
                    const PairPlanOptions& options) {
  PairPlan plan;
  std::vector<int> posed;
  std::vector<const BoardView*> posed_views;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto at = views.find(names[i]);
    if (at == views.end()) continue;
    posed.push_back(static_cast<int>(i));
    posed_views.push_back(&at->second);
  }
  plan.posed = static_cast<int>(posed.size());
  plan.unposed = static_cast<int>(names.size()) - plan.posed;
  std::set<std::pair<int, int>> chosen;
  auto choose = [&](int a, int b) { chosen.emplace(std::min(a, b), std::max(a, b)); };
  if (!posed.empty()) {
    plan.look_at_mm = common_look_at(posed_views);
    std::vector<Eigen::Vector3d> direction;
    for (const BoardView* v : posed_views) direction.push_back((v->centre_mm - plan.look_at_mm).normalized());
    const double cos_max = std::cos(options.max_angle_deg * M_PI / 180.0);
    for (std::size_t a = 0; a < posed.size(); ++a) {
      std::vector<std::pair<double, int>> by_angle;  // (-cos, index): nearest first
      for (std::size_t b = 0; b < posed.size(); ++b) {
        if (a == b) continue;
        const double c = direction[a].dot(direction[b]);
        if (c >= cos_max) choose(posed[a], posed[b]);
        by_angle.emplace_back(-c, static_cast<int>(b));
      }
      std::sort(by_angle.begin(), by_angle.end());
      const int n = std::min<int>(options.min_neighbours, static_cast<int>(by_angle.size()));
      for (int k = 0; k < n; ++k) choose(posed[a], posed[by_angle[k].second]);
    }
  }
  std::set<int> posed_set(posed.begin(), posed.end());
  for (int i = 0; i < static_cast<int>(names.size()); ++i) {
    if (posed_set.count(i)) continue;
    for (int j = 0; j < static_cast<int>(names.size()); ++j)
      if (j != i) choose(i, j);
  }
  for (const auto& [a, b] : chosen) plan.pairs.emplace_back(names[a], names[b]);
  return plan;
}

}  // namespace ttool::scan
