#include "ttool/scan/camera_check.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "ttool/scan/board_pairs.hpp"

namespace ttool::scan {

namespace {

// Chessboard corners only: marker corners carry a blur bias of about a pixel, which would hide
// the few pixels a misplaced camera misses by.
std::optional<double> chessboard_rms_px(const ColmapImage& image, const Camera& camera,
                                        const scale::BoardDetection& detection,
                                        const std::unordered_map<int, Eigen::Vector3d>& board_xyz, int min_corners) {
  double sum = 0.0;
  int n = 0;
  for (const auto& c : detection.corners) {
    const auto at = board_xyz.find(c.corner_id);
    if (at == board_xyz.end()) continue;
    const Eigen::Vector3d p = image.camera_from_world * at->second;
    const auto px = p.z() > 0.0 ? camera.project(p) : std::nullopt;
    sum += px ? (*px - c.pixel).squaredNorm() : 1e12;
    ++n;
  }
  if (n < min_corners) return std::nullopt;
  return std::sqrt(sum / n);
}

// Removes the photos' observations from the points' tracks; points then seen by fewer than 2
// photos go.
void forget_observations(SparseModel& model, const std::set<int>& image_ids) {
  for (int id : image_ids) {
    auto& ids = model.images.at(id).point3d_ids;
    std::fill(ids.begin(), ids.end(), -1);
  }
  for (auto it = model.points.begin(); it != model.points.end();) {
    auto& track = it->second.track;
    track.erase(std::remove_if(track.begin(), track.end(),
                               [&](const ColmapTrackElement& e) { return image_ids.count(e.image_id) > 0; }),
                track.end());
    if (track.size() >= 2) {
      ++it;
      continue;
    }
    for (const auto& e : track) model.images.at(e.image_id).point3d_ids.at(e.keypoint_index) = -1;
    it = model.points.erase(it);
  }
}

}  // namespace

CameraCheck check_cameras_against_board(const SparseModel& metric,
                                        const std::map<std::string, scale::BoardDetection>& detections,
                                        const scale::Board& board, const CameraCheckOptions& options) {
  CameraCheck check;
  const auto board_xyz = board_corner_positions(board);
  std::vector<std::pair<const ColmapImage*, double>> rms;
  for (const auto& [id, image] : metric.images) {
    const auto it = detections.find(image.name);
    if (it == detections.end()) continue;
    const auto r = chessboard_rms_px(image, metric.cameras.at(image.camera_id), it->second, board_xyz,
                                     std::max(options.min_corners, 1));
    if (r) rms.emplace_back(&image, *r);
  }
  check.checked = static_cast<int>(rms.size());
  if (rms.empty()) return check;
  std::vector<double> values;
  for (const auto& [image, r] : rms) values.push_back(r);
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  check.bound_px =
      std::clamp(options.median_factor * values[values.size() / 2], options.min_bound_px, options.max_bound_px);
  for (const auto& [image, r] : rms) {
    if (r <= check.bound_px) {
      ++check.agreeing;
      continue;
    }
    MisplacedCamera m{image->name, r, std::nullopt, std::numeric_limits<double>::quiet_NaN()};
    const auto views = board_views({{image->name, detections.at(image->name)}}, board, metric.cameras.at(image->camera_id));
    if (!views.empty()) {
      m.camera_from_board = views.begin()->second.camera_from_board;
      m.offset_mm = (image->centre() - views.begin()->second.centre_mm).norm();
    }
    check.misplaced.push_back(m);
  }
  return check;
}

void repose_misplaced_cameras(SparseModel& model, const CameraCheck& check, const scale::Similarity& s) {
  if (check.misplaced.empty() || !check.model_agrees()) return;
  std::map<std::string, Eigen::Isometry3d> poses;
  for (const auto& m : check.misplaced)
    if (m.camera_from_board) poses.emplace(m.name, *m.camera_from_board);
  std::set<int> moved;
  for (auto& [id, image] : model.images) {
    const auto pose = poses.find(image.name);
    if (pose == poses.end()) continue;
    // x_cam = R_cb (s R x + t) + t_cb, and a pose in model units may be divided by s.
    const Eigen::Isometry3d& T = pose->second;
    image.camera_from_world.linear() = T.linear() * s.rotation;
    image.camera_from_world.translation() = (T.linear() * s.translation + T.translation()) / s.scale;
    moved.insert(id);
  }
  forget_observations(model, moved);
}

void remove_images(SparseModel& model, const std::set<std::string>& names) {
  std::set<int> ids;
  for (const auto& [id, image] : model.images)
    if (names.count(image.name)) ids.insert(id);
  forget_observations(model, ids);
  for (int id : ids) model.images.erase(id);
}

}  // namespace ttool::scan
