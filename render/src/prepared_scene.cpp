#include "ttool/render/prepared_scene.hpp"

#include <cmath>
#include <string>

#include "prepared_scene_impl.hpp"
#include "shading_normals.hpp"
#include "ttool/core/error.hpp"

namespace ttool::render {
namespace {

std::string object_name(std::size_t index) { return "scene object " + std::to_string(index); }

void validate(const SceneObject& object, std::size_t index) {
  if (!object.mesh) throw Error(object_name(index) + " has no mesh; set SceneObject::mesh.");
  const TriangleMesh& mesh = *object.mesh;
  for (const auto& v : mesh.vertices) {
    if (!v.allFinite()) throw Error(object_name(index) + " has a non-finite vertex; repair the mesh.");
  }
  const int n = static_cast<int>(mesh.vertices.size());
  for (const auto& f : mesh.faces) {
    if (f.minCoeff() < 0 || f.maxCoeff() >= n) {
      throw Error(object_name(index) + " has a face index outside its " + std::to_string(n) +
                  " vertices; repair the mesh.");
    }
  }
  if (!mesh.brush.empty() && mesh.brush.size() != mesh.vertices.size()) {
    throw Error(object_name(index) + " has " + std::to_string(mesh.brush.size()) + " brush directions for " +
                std::to_string(n) + " vertices; give one per vertex or none.");
  }
  if (!object.world_from_model.matrix().allFinite()) {
    throw Error(object_name(index) + " has a non-finite pose; fix SceneObject::world_from_model.");
  }
}

PreparedObject prepare_object(const SceneObject& object) {
  const TriangleMesh& mesh = *object.mesh;
  const Eigen::Isometry3d& pose = object.world_from_model;
  const Eigen::Matrix3d rotation = pose.rotation();
  PreparedObject out;
  out.mesh = object.mesh;
  out.bsdf = make_bsdf(object.material);
  out.instance_id = object.instance_id;
  out.vertices.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d w = pose * v;
    out.vertices.push_back(w.cast<float>());
    out.extent = std::max(out.extent, static_cast<float>(w.cwiseAbs().maxCoeff()));
  }
  const auto faces = face_normals(mesh);
  out.face_normals.reserve(faces.size());
  for (const auto& n : faces) out.face_normals.push_back((rotation * n).cast<float>());
  if (object.normals == ShadingNormals::smooth) {
    const auto corners = smooth_corner_normals(mesh, faces, object.crease_angle_deg);
    out.corner_normals.reserve(corners.size());
    for (const auto& n : corners) out.corner_normals.push_back((rotation * n).cast<float>());
  }
  if (mesh.has_brush()) {
    out.brush.reserve(mesh.brush.size());
    for (const auto& b : mesh.brush) out.brush.push_back((rotation.cast<float>() * b));
  }
  const Eigen::Vector3d axis =
      object.fallback_brush_axis.norm() > 0.0 ? object.fallback_brush_axis.normalized() : Eigen::Vector3d::UnitZ();
  out.fallback_brush = (rotation * axis).cast<float>();
  return out;
}

EmbreeGeometry make_geometry(const PreparedObject& object) {
  RTCGeometry geometry = rtcNewGeometry(embree_device(), RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                               3 * sizeof(float), object.vertices.size()));
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                 3 * sizeof(unsigned), object.mesh->faces.size()));
  check_embree("allocating mesh buffers");
  for (std::size_t i = 0; i < object.vertices.size(); ++i) {
    for (int c = 0; c < 3; ++c) vertices[i * 3 + c] = object.vertices[i][c];
  }
  for (std::size_t i = 0; i < object.mesh->faces.size(); ++i) {
    for (int c = 0; c < 3; ++c) indices[i * 3 + c] = static_cast<unsigned>(object.mesh->faces[i][c]);
  }
  rtcCommitGeometry(geometry);
  check_embree("committing a mesh");
  return EmbreeGeometry(geometry);
}

AreaLight make_area_light(const PreparedObject& object, int index, const Emitter& emitter) {
  std::vector<float> areas;
  areas.reserve(object.mesh->faces.size());
  double total = 0.0;
  for (const auto& f : object.mesh->faces) {
    const float a =
        0.5f *
        (object.vertices[f[1]] - object.vertices[f[0]]).cross(object.vertices[f[2]] - object.vertices[f[0]]).norm();
    areas.push_back(a);
    total += a;
  }
  AreaLight light;
  light.object = index;
  light.area = static_cast<float>(total);
  light.triangles = Distribution1D(std::move(areas));
  light.radiance = emitter.radiance;
  light.two_sided = emitter.two_sided;
  return light;
}

std::unique_ptr<EnvironmentLight> make_environment(const EnvironmentDesc& desc) {
  std::shared_ptr<const Image> image = desc.image;
  if (!image) {
    image = desc.map.empty() ? std::make_shared<const Image>(make_workshop_environment(desc.procedural_seed))
                             : load_image(desc.map);
  }
  const Eigen::Matrix3d& r = desc.world_from_env;
  if (!r.allFinite() || (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
      r.determinant() < 0.0) {
    throw Error("EnvironmentDesc::world_from_env is not a rotation; give an orthonormal matrix with determinant +1.");
  }
  return std::make_unique<EnvironmentLight>(std::move(image), r.cast<float>(), desc.intensity);
}

}  // namespace

PreparedScene::PreparedScene(const Scene& scene) : impl_(std::make_unique<Impl>()) {
  Impl& impl = *impl_;
  impl.world_from_camera = scene.world_from_camera;
  impl.environment = make_environment(scene.environment);
  impl.environment_visible = scene.environment.visible_to_camera;
  impl.scene = EmbreeScene(rtcNewScene(embree_device()));
  rtcSetSceneFlags(impl.scene.get(), RTC_SCENE_FLAG_ROBUST);
  check_embree("creating the scene");
  impl.objects.reserve(scene.objects.size());
  impl.light_of_object.assign(scene.objects.size(), -1);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    validate(scene.objects[i], i);
    PreparedObject object = prepare_object(scene.objects[i]);
    object.geometry = make_geometry(object);
    rtcAttachGeometryByID(impl.scene.get(), object.geometry.get(), static_cast<unsigned>(i));
    check_embree("adding a mesh to the scene");
    if (const Emitter* emitter = object.bsdf->emitter()) {
      impl.light_of_object[i] = static_cast<int>(impl.lights.size());
      impl.lights.push_back(make_area_light(object, static_cast<int>(i), *emitter));
    }
    impl.objects.push_back(std::move(object));
  }
  rtcCommitScene(impl.scene.get());
  check_embree("building the BVH");
}

PreparedScene::~PreparedScene() = default;

const Eigen::Isometry3d& PreparedScene::world_from_camera() const { return impl_->world_from_camera; }

int PreparedScene::object_count() const { return static_cast<int>(impl_->objects.size()); }

RTCScene PreparedScene::Impl::silhouette_scene(int object) const {
  std::lock_guard<std::mutex> lock(silhouette_mutex_);
  if (silhouettes_.size() != objects.size()) silhouettes_.resize(objects.size());
  EmbreeScene& scene = silhouettes_[object];
  if (!scene) {
    scene = EmbreeScene(rtcNewScene(embree_device()));
    rtcSetSceneFlags(scene.get(), RTC_SCENE_FLAG_ROBUST);
    rtcAttachGeometryByID(scene.get(), objects[object].geometry.get(), 0);
    rtcCommitScene(scene.get());
    check_embree("building a single-object BVH");
  }
  return scene.get();
}

}  // namespace ttool::render
