// Reading either form of a COLMAP model, checking it, and moving it by a similarity.
#include <fmt/format.h>

#include <cmath>

#include "ttool/core/colmap_model.hpp"
#include "ttool/core/error.hpp"

namespace ttool {

namespace {

bool has_all(const std::filesystem::path& dir, const char* ext) {
  for (const char* stem : {"cameras", "images", "points3D"})
    if (!std::filesystem::is_regular_file(dir / (std::string(stem) + ext))) return false;
  return true;
}

}  // namespace

bool has_sparse_model(const std::filesystem::path& dir) { return has_all(dir, ".bin") || has_all(dir, ".txt"); }

SparseModel read_sparse_model(const std::filesystem::path& dir) {
  if (has_all(dir, ".bin")) return read_sparse_model_binary(dir);
  if (has_all(dir, ".txt")) return read_sparse_model_text(dir);
  throw Error(fmt::format("{} holds no COLMAP sparse model (cameras, images and points3D as .bin or .txt); point to "
                          "the folder the mapper wrote, such as WORKDIR/sparse.",
                          dir.string()));
}

void check_sparse_model(const SparseModel& model, const std::filesystem::path& dir) {
  auto fail = [&](const std::string& fault) {
    throw Error(fmt::format("{}: {}; the model is inconsistent, so run COLMAP's mapper again.", dir.string(), fault));
  };
  for (const auto& [id, image] : model.images) {
    if (!model.cameras.count(image.camera_id)) fail(fmt::format("image {} uses camera {}, which is not in cameras", id, image.camera_id));
    if (image.keypoints.size() != image.point3d_ids.size()) fail(fmt::format("image {} has keypoints without point ids", id));
  }
  for (const auto& [id, point] : model.points) {
    for (const auto& e : point.track) {
      const auto it = model.images.find(e.image_id);
      if (it == model.images.end()) fail(fmt::format("point {} is seen in image {}, which is not in images", id, e.image_id));
      const auto& ids = it->second.point3d_ids;
      if (e.keypoint_index < 0 || static_cast<std::size_t>(e.keypoint_index) >= ids.size()) {
        fail(fmt::format("point {} names keypoint {} of image {}, which has {}", id, e.keypoint_index, e.image_id, ids.size()));
      }
      if (ids[static_cast<std::size_t>(e.keypoint_index)] != id) {
        fail(fmt::format("keypoint {} of image {} does not point back at point {}", e.keypoint_index, e.image_id, id));
      }
    }
  }
}

SparseModel transformed(const SparseModel& model, double scale, const Eigen::Matrix3d& rotation,
                        const Eigen::Vector3d& translation) {
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    throw Error(fmt::format("transformed: the scale {} is not a positive finite number; a similarity needs s > 0.", scale));
  }
  SparseModel out = model;
  // x_cam = R_c x + t_c with x = R^T (x' - t) / s; scaling the camera frame by s as well keeps
  // every projection: s x_cam = R_c R^T x' + (s t_c - R_c R^T t).
  for (auto& [id, image] : out.images) {
    const Eigen::Matrix3d rc = image.camera_from_world.linear() * rotation.transpose();
    const Eigen::Vector3d tc = scale * image.camera_from_world.translation() - rc * translation;
    image.camera_from_world.linear() = rc;
    image.camera_from_world.translation() = tc;
  }
  for (auto& [id, point] : out.points) point.position = scale * (rotation * point.position) + translation;
  return out;
}

}  // namespace ttool
