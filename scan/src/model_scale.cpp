#include "ttool/scan/model_scale.hpp"

#include <fmt/format.h>

#include "ttool/core/error.hpp"

namespace ttool::scan {

ModelScale scale_model(const SparseModel& model, const std::map<std::string, scale::BoardDetection>& detections,
                       const scale::Board& board, const scale::ScaleOptions& options) {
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
  return out;
}

}  // namespace ttool::scan
