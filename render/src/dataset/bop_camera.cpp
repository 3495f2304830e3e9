#include "bop_camera.hpp"

#include "bop_json_layout.hpp"
#include "ttool/core/camera_io.hpp"
#include "ttool/core/pose_formats.hpp"

namespace ttool::render::dataset {

std::string bop_camera_json_text(const Camera& camera, double depth_scale) {
  nlohmann::json j = {{"cx", camera.cx()}, {"cy", camera.cy()},         {"depth_scale", depth_scale},
                      {"fx", camera.fx()}, {"fy", camera.fy()},         {"height", camera.height()},
                      {"width", camera.width()}};
  const nlohmann::json bop = to_bop_json(camera);
  if (bop.contains("cam_model")) j["cam_model"] = bop["cam_model"];
  return object_with_listed_arrays(j);
}

nlohmann::json bop_scene_camera(const Camera& camera, double depth_scale, const Eigen::Isometry3d& world_from_camera) {
  nlohmann::json j = to_bop_json(camera);
  j["depth_scale"] = depth_scale;
  // BOP names the world-to-camera transform like a model pose: reuse that writer and rename.
  const nlohmann::json w2c = to_bop_json(Pose(world_from_camera.inverse(Eigen::Isometry)));
  j["cam_R_w2c"] = w2c["cam_R_m2c"];
  j["cam_t_w2c"] = w2c["cam_t_m2c"];
  return j;
}

}  // namespace ttool::render::dataset
