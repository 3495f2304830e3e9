#include "ttool/scan/model_scale.hpp"

#include <fmt/format.h>

#include "ttool/core/error.hpp"

namespace ttool::scan {

ModelScale scale_model(const SparseModel& model, const std::map<std::string, scale::BoardDetection>& detections,
                       const scale::Board& board, const scale::ScaleOptions& options,
                       const std::optional<scale::BoardBundleOptions>& bundle) {
  std::vector<scale::View> views;
  for (const auto& [id, image] : model.images) {
    const auto it = detections.find(image.name);
    if (it == detections.end() || it->second.corners.empty()) continue;
    views.push_back({image.name, model.cameras.at(image.camera_id), image.camera_from_world, it->second.corners});
  }
  ModelScale out;
  out.photos_with_corners = static_cast<int>(views.size());
  if (views.size() < 2) {
    throw Error(fmt::format("board corners were found in only {} of the {} registered photos, but a corner must be "
                            "seen in at least 2 to be triangulated; take more photos that show the whole board from "
                            "different angles.",
                            views.size(), model.images.size()));
  }
  out.estimate = scale::estimate_scale_from_board(board, views, options);
  const scale::Similarity& s = out.estimate.sfm_to_board;
  out.metric = transformed(model, s.scale, s.rotation, s.translation);
  if (!bundle) return out;

  // Corners the similarity rejected (misprinted, mislabelled) must not hold the cameras.
  std::map<int, Eigen::Vector3d> board_points;
  for (const scale::BoardPoint& c : board.all_corners()) board_points[c.id] = c.position_mm;
  for (int id : out.estimate.outlier_ids) board_points.erase(id);
  std::map<int, std::vector<scale::CornerObservation>> corners;
  for (const auto& [id, image] : out.metric.images) {
    const auto it = detections.find(image.name);
    if (it != detections.end()) corners[id] = it->second.corners;
  }
  out.bundle = scale::refine_with_board(out.metric, corners, board_points, *bundle);
  std::vector<scale::View> refined;
  for (const auto& [id, image] : out.metric.images) {
    const auto it = corners.find(id);
    if (it == corners.end() || it->second.empty()) continue;
    refined.push_back({image.name, out.metric.cameras.at(image.camera_id), image.camera_from_world, it->second});
  }
  out.after_bundle = scale::estimate_scale_from_board(board, refined, options);
  return out;
}

}  // namespace ttool::scan
