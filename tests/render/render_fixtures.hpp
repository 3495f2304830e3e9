#pragma once
// Small scenes and cameras shared by the renderer tests. Each test builds its own meshes.
#include <filesystem>
#include <memory>
#include <string>

#include "ttool/core/camera.hpp"
#include "ttool/core/camera_io.hpp"
#include "ttool/render/image.hpp"
#include "ttool/render/recipe_frame.hpp"
#include "ttool/render/scene.hpp"
#include "ttool/render/shapes.hpp"

namespace ttool::render::test {

// An environment of constant radiance `value` in every direction.
inline std::shared_ptr<const Image> uniform_environment(float value) {
  auto image = std::make_shared<Image>(16, 8);
  for (auto& v : image->rgb) v = value;
  return image;
}

inline Scene empty_scene(float environment_radiance, bool environment_visible = true) {
  Scene scene;
  scene.environment.image = uniform_environment(environment_radiance);
  scene.environment.visible_to_camera = environment_visible;
  return scene;
}

inline SceneObject object_at(TriangleMesh mesh, const Eigen::Vector3d& position_mm, MaterialDesc material,
                             std::uint16_t id) {
  SceneObject object;
  object.mesh = std::make_shared<const TriangleMesh>(std::move(mesh));
  object.world_from_model = Eigen::Translation3d(position_mm) * Eigen::Isometry3d::Identity();
  object.material = std::move(material);
  object.instance_id = id;
  return object;
}

inline Camera small_pinhole(int width = 96, int height = 72) {
  return Camera::pinhole(width, height, 0.9 * width, 0.9 * width, 0.5 * (width - 1), 0.5 * (height - 1));
}

// A synthetic equidistant-like fisheye of about 190° field on a 320×240 sensor: the image corners
// lie outside its valid field.
inline Camera synthetic_fisheye() {
  return Camera::fisheye(320, 240, 88.0, 88.0, 159.3, 120.6, {0.02, -0.01, 0.004, -0.001});
}

inline Camera ttool_camera(const std::filesystem::path& data) {
  return read_opencv_camera_yaml(data / "ttool" / "calibration_orange_A_1280_720_r.yml");
}

// A bit-like rod of the given typology (Ø10 × 150, canonical frame: along +z from the chuck end).
inline RecipeTool rod_tool(const std::string& typology) {
  RecipeTool tool;
  tool.id = typology + "_10_150";
  tool.typology = typology;
  tool.obj_id = 1;
  TriangleMesh mesh = make_cylinder(5.0, 150.0, 32);
  for (const auto& v : mesh.vertices) tool.bounds.extend(v);
  tool.mesh = std::make_shared<const TriangleMesh>(std::move(mesh));
  return tool;
}

}  // namespace ttool::render::test
