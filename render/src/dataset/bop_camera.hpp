#pragma once
// BOP camera entries: the dataset-wide camera.json and one frame's scene_camera.json entry.
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <string>

#include "ttool/core/camera.hpp"

namespace ttool::render::dataset {

// camera.json: fx fy cx cy width height depth_scale, plus cam_model for distorted lenses.
std::string bop_camera_json_text(const Camera& camera, double depth_scale);

// scene_camera.json entry: cam_K (and cam_model), depth_scale, cam_R_w2c, cam_t_w2c (mm).
nlohmann::json bop_scene_camera(const Camera& camera, double depth_scale, const Eigen::Isometry3d& world_from_camera);

}  // namespace ttool::render::dataset
