#pragma once
#include <memory>
#include <mutex>
#include <vector>

#include "embree_device.hpp"
#include "ttool/render/bsdf.hpp"
#include "ttool/render/distribution.hpp"
#include "ttool/render/environment.hpp"
#include "ttool/render/prepared_scene.hpp"

namespace ttool::render {

struct EmbreeGeometryDeleter {
  void operator()(RTCGeometryTy* geometry) const { rtcReleaseGeometry(geometry); }
};
using EmbreeGeometry = std::unique_ptr<RTCGeometryTy, EmbreeGeometryDeleter>;

// One scene object in world coordinates; its index is its Embree geometry id.
struct PreparedObject {
  std::shared_ptr<const TriangleMesh> mesh;  // model frame, for solid textures
  std::unique_ptr<Bsdf> bsdf;
  std::uint16_t instance_id = 0;
  std::vector<Eigen::Vector3f> vertices;        // world
  std::vector<Eigen::Vector3f> face_normals;    // world, unit
  std::vector<Eigen::Vector3f> corner_normals;  // world, 3 per face; empty for flat shading
  std::vector<Eigen::Vector3f> brush;           // world, per vertex; empty: use fallback_brush
  Eigen::Vector3f fallback_brush = Eigen::Vector3f::UnitZ();
  float extent = 0.0f;  // largest |coordinate|, for ray offsets
  EmbreeGeometry geometry;
};

// An emissive object sampled for next-event estimation: a triangle chosen by area, then a
// uniform point on it.
struct AreaLight {
  int object = 0;
  float area = 0.0f;
  Distribution1D triangles{std::vector<float>{1.0f}};
  Rgb radiance = Rgb::Zero();
  bool two_sided = false;
};

struct PreparedScene::Impl {
  EmbreeScene scene;
  std::vector<PreparedObject> objects;
  std::vector<AreaLight> lights;
  std::vector<int> light_of_object;  // index into lights, or -1
  std::unique_ptr<EnvironmentLight> environment;
  bool environment_visible = true;
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();

  // A BVH holding one object alone, for silhouettes that ignore occluders; built on first use.
  RTCScene silhouette_scene(int object) const;

 private:
  mutable std::mutex silhouette_mutex_;
  mutable std::vector<EmbreeScene> silhouettes_;
};

}  // namespace ttool::render
