#pragma once
// A scene description: plain data, cheap to build per image. PreparedScene turns it into the
// Embree acceleration structure and run-time materials.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "ttool/core/triangle_mesh.hpp"
#include "ttool/render/image.hpp"
#include "ttool/render/material.hpp"

namespace ttool::render {

enum class ShadingNormals {
  geometric,  // flat facets: right for planar parts and for meshes already finely tessellated
  smooth,     // per-corner normals averaged over faces within crease_angle_deg: curved parts
};

struct SceneObject {
  std::shared_ptr<const TriangleMesh> mesh;  // model frame, mm
  // Model → world. When the world frame is the camera frame (Scene::world_from_camera left at
  // identity) this is the model-to-camera pose T_cm of the other modules.
  Eigen::Isometry3d world_from_model = Eigen::Isometry3d::Identity();
  MaterialDesc material = Diffuse{};
  // The value this object writes into the instance mask; 0 marks unlabelled geometry (ground,
  // background, lights). Labelled ids should be unique within a scene.
  std::uint16_t instance_id = 0;
  ShadingNormals normals = ShadingNormals::geometric;
  float crease_angle_deg = 40.0f;
  // The anisotropy tangent where the mesh has no per-vertex brush directions: this model-frame
  // axis projected onto the surface (the tool axis, +z, for bits and bars; docs/canonical-frame.md).
  Eigen::Vector3d fallback_brush_axis = Eigen::Vector3d::UnitZ();
};

struct EnvironmentDesc {
  // An equirectangular radiance image already in memory; takes precedence over `map`.
  std::shared_ptr<const Image> image;
  // An equirectangular HDR/EXR map (e.g. shared/data/hdri/*_1k.hdr); with neither, the
  // procedural workshop of make_workshop_environment(procedural_seed).
  std::filesystem::path map;
  std::uint32_t procedural_seed = 1;
  float intensity = 1.0f;
  // Environment frame (+z zenith, see environment.hpp) → world.
  Eigen::Matrix3d world_from_env = Eigen::Matrix3d::Identity();
  // False: camera rays that escape see black (the masks then separate foreground cleanly), while
  // reflections and lighting still use the map.
  bool visible_to_camera = true;
};

// The environment orientation that puts the map's zenith along `up_world` and its centre column
// along `toward_world` (projected onto the horizon), turned by `yaw_deg` about the zenith.
Eigen::Matrix3d orient_environment(const Eigen::Vector3d& up_world, const Eigen::Vector3d& toward_world,
                                   double yaw_deg = 0.0);

struct Scene {
  std::vector<SceneObject> objects;
  EnvironmentDesc environment;
  // Camera → world (camera axes x right, y down, z forward). Identity: the world is the camera
  // frame and object poses are model-to-camera.
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();

  // Adds a one-sided rectangular area light: corner + s·edge_u + t·edge_v, s, t in [0, 1],
  // emitting towards edge_u × edge_v.
  void add_area_light(const Eigen::Vector3d& corner_mm, const Eigen::Vector3d& edge_u_mm,
                      const Eigen::Vector3d& edge_v_mm, const Rgb& radiance);
};

}  // namespace ttool::render
