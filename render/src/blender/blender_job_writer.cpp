#include <fmt/format.h>

#include <string>

#include "../shading_normals.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"
#include "ttool/core/mesh_io.hpp"
#include "ttool/render/blender_export.hpp"
#include "ttool/render/environment.hpp"
#include "ttool/render/image_output.hpp"

namespace ttool::render {
namespace {

nlohmann::json matrix_json(const Eigen::Matrix4d& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

nlohmann::json matrix_json(const Eigen::Matrix3d& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2)});
  return rows;
}

// OBJ in the model frame (mm). With smooth shading every face corner gets the renderer's own
// corner normal (crease angle included) as a `vn`, so Blender interpolates the same normals.
std::string obj_text(const TriangleMesh& mesh, const SceneObject& object) {
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "# ttool Blender export: model frame, millimetres\n");
  for (const auto& v : mesh.vertices) fmt::format_to(std::back_inserter(out), "v {:.6f} {:.6f} {:.6f}\n", v.x(), v.y(), v.z());
  if (object.normals == ShadingNormals::smooth) {
    const auto corners = smooth_corner_normals(mesh, face_normals(mesh), object.crease_angle_deg);
    for (const auto& n : corners) fmt::format_to(std::back_inserter(out), "vn {:.6f} {:.6f} {:.6f}\n", n.x(), n.y(), n.z());
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
      const auto& t = mesh.faces[f];
      fmt::format_to(std::back_inserter(out), "f {}//{} {}//{} {}//{}\n", t[0] + 1, 3 * f + 1, t[1] + 1, 3 * f + 2,
                     t[2] + 1, 3 * f + 3);
    }
  } else {
    for (const auto& t : mesh.faces) fmt::format_to(std::back_inserter(out), "f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
  }
  return fmt::to_string(out);
}

// Per-vertex brush directions; where the mesh has none, the object's fallback axis, which the
// renderer uses the same way (projected onto the surface).
std::string brush_text(const TriangleMesh& mesh, const SceneObject& object) {
  if (mesh.has_brush()) return to_brush_text(mesh);
  TriangleMesh with_brush;
  with_brush.vertices = mesh.vertices;
  with_brush.brush.assign(mesh.vertices.size(), object.fallback_brush_axis.normalized().cast<float>());
  return to_brush_text(with_brush);
}

nlohmann::json environment_json(const EnvironmentDesc& env, std::size_t scene_index,
                                 const std::filesystem::path& job_dir) {
  nlohmann::json out = {{"intensity", env.intensity},
                        {"world_from_env", matrix_json(env.world_from_env)},
                        {"env_from_world", matrix_json(Eigen::Matrix3d(env.world_from_env.transpose()))},
                        {"visible_to_camera", env.visible_to_camera}};
  if (!env.image && !env.map.empty()) {
    if (!std::filesystem::exists(env.map)) {
      throw Error("the environment map " + env.map.string() + " does not exist; pass an existing HDR or EXR file.");
    }
    out["map"] = std::filesystem::absolute(env.map).lexically_normal().string();
    return out;
  }
  // An image in memory or the procedural workshop: Blender reads it from a linear EXR.
  const Image image = env.image ? *env.image : make_workshop_environment(env.procedural_seed);
  RenderOutput pixels;
  pixels.width = image.width;
  pixels.height = image.height;
  pixels.rgb = image.rgb;
  const std::string name = "env_s" + std::to_string(scene_index) + ".exr";
  write_rgb_image(job_dir / name, pixels);
  out["map"] = (job_dir / name).string();
  return out;
}

void check_frame_name(const std::string& name) {
  const bool ok = !name.empty() && name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                                           "0123456789_-.") == std::string::npos;
  if (!ok || name.front() == '.') {
    throw Error("the Blender frame name '" + name + "' is not a plain file stem; use letters, digits, '_', '-' and '.'.");
  }
}

nlohmann::json camera_json(const Camera& camera, const Eigen::Isometry3d& world_from_camera) {
  const BlenderCamera cam = blender_camera(camera, world_from_camera);
  return {{"width", cam.width},
          {"height", cam.height},
          {"sensor_width_mm", cam.sensor_width_mm},
          {"lens_mm", cam.lens_mm},
          {"shift_x", cam.shift_x},
          {"shift_y", cam.shift_y},
          {"pixel_aspect_x", cam.pixel_aspect_x},
          {"pixel_aspect_y", cam.pixel_aspect_y},
          {"matrix_world", matrix_json(cam.matrix_world)},
          {"opencv",
           {{"fx", camera.fx()},
            {"fy", camera.fy()},
            {"cx", camera.cx()},
            {"cy", camera.cy()},
            {"world_from_camera", matrix_json(world_from_camera.matrix())}}}};
}

// Recipe frames share their tool meshes (one shared_ptr per tool): written once per job, as
// the OBJ depends only on the mesh and how it is shaded.
struct MeshKey {
  const TriangleMesh* mesh;
  bool smooth;
  float crease_angle_deg;
  Eigen::Vector3d fallback_brush_axis;
  bool operator==(const MeshKey& o) const {
    return mesh == o.mesh && smooth == o.smooth && crease_angle_deg == o.crease_angle_deg &&
           fallback_brush_axis == o.fallback_brush_axis;
  }
};

}  // namespace

std::filesystem::path write_blender_job(const BlenderJob& job, const std::filesystem::path& job_dir) {
  std::filesystem::create_directories(job_dir / "meshes");
  const std::filesystem::path dir = std::filesystem::absolute(job_dir).lexically_normal();
  nlohmann::json scenes = nlohmann::json::array();
  std::vector<std::pair<MeshKey, std::string>> written_meshes;
  for (std::size_t s = 0; s < job.scenes.size(); ++s) {
    const BlenderSceneJob& scene_job = job.scenes[s];
    const RenderOptions& o = scene_job.options;
    if (o.max_bounces < 0) throw Error("RenderOptions::max_bounces must not be negative for the Blender export.");
    nlohmann::json objects = nlohmann::json::array();
    for (std::size_t i = 0; i < scene_job.scene.objects.size(); ++i) {
      const SceneObject& object = scene_job.scene.objects[i];
      if (!object.mesh || object.mesh->faces.empty()) {
        throw Error("scene object " + std::to_string(i) + " has no mesh; give every object a triangle mesh.");
      }
      const MeshKey key{object.mesh.get(), object.normals == ShadingNormals::smooth, object.crease_angle_deg,
                        object.fallback_brush_axis};
      std::string stem;
      for (const auto& [k, written] : written_meshes) {
        if (k == key) stem = written;
      }
      if (stem.empty()) {
        stem = "meshes/s" + std::to_string(s) + "_o" + std::to_string(i);
        write_file_atomic(dir / (stem + ".obj"), obj_text(*object.mesh, object));
        write_file_atomic(dir / (stem + ".brush"), brush_text(*object.mesh, object));
        written_meshes.emplace_back(key, stem);
      }
      objects.push_back({{"name", "object_" + std::to_string(i)},
                         {"mesh", stem + ".obj"},
                         {"brush", stem + ".brush"},
                         {"smooth", object.normals == ShadingNormals::smooth},
                         {"world_from_model", matrix_json(object.world_from_model.matrix())},
                         {"instance_id", object.instance_id},
                         {"material", blender_material(object.material)}});
    }
    // Cycles' clamp limits the sum of R, G and B; a luminance limit of L is about that sum at
    // 3 L for grey light, exact only for ClampMeasure::rgb_sum.
    const bool exact_clamp = o.clamp_measure == RenderOptions::ClampMeasure::rgb_sum;
    nlohmann::json integrator = {
        {"max_bounces", o.max_bounces},
        {"clamp_direct", 0.0},
        {"clamp_indirect", exact_clamp ? o.max_indirect_luminance : 3.0f * o.max_indirect_luminance},
        {"clamp_is_exact", exact_clamp || o.max_indirect_luminance <= 0.0f}};
    nlohmann::json frames = nlohmann::json::array();
    for (const BlenderFrame& frame : scene_job.frames) {
      check_frame_name(frame.name);
      if (frame.samples_per_pixel < 1) {
        throw Error("Blender frame '" + frame.name + "' needs at least 1 sample per pixel.");
      }
      nlohmann::json frame_json = {{"name", frame.name},
                                   {"seed", frame.seed},
                                   {"samples", frame.samples_per_pixel},
                                   {"camera", camera_json(frame.camera, frame.world_from_camera)}};
      if (frame.labels && frame.labels->rays.empty()) {
        frame_json["labels"] = {{"camera", camera_json(frame.labels->camera, frame.world_from_camera)},
                                {"full_mask_ids", frame.labels->full_mask_ids}};
      } else if (frame.labels) {
        frame_json["labels"] = {{"rays", std::filesystem::absolute(frame.labels->rays).lexically_normal().string()},
                                {"width", frame.labels->rays_width},
                                {"height", frame.labels->rays_height},
                                {"world_from_camera", matrix_json(frame.world_from_camera.matrix())},
                                {"full_mask_ids", frame.labels->full_mask_ids}};
      }
      frames.push_back(frame_json);
    }
    scenes.push_back({{"objects", objects},
                      {"environment", environment_json(scene_job.scene.environment, s, dir)},
                      {"integrator", integrator},
                      {"frames", frames}});
  }
  const nlohmann::json root = {{"format", "ttool-blender-job"},
                               {"version", 1},
                               {"units", "mm"},
                               {"threads", job.threads},
                               {"scenes", scenes}};
  const std::filesystem::path path = dir / "job.json";
  write_file_atomic(path, root.dump(1) + "\n");
  return path;
}

}  // namespace ttool::render
