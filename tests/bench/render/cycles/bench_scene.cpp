#include "bench_scene.hpp"

#include <memory>

#include "ttool/core/error.hpp"
#include "ttool/core/mesh_io.hpp"
#include "ttool/render/shapes.hpp"

namespace ttool::bench {
namespace {

double max_radius(const TriangleMesh& mesh) {
  double r = 0.0;
  for (const auto& v : mesh.vertices) r = std::max(r, std::hypot(v.x(), v.y()));
  return r;
}

double length_of(const TriangleMesh& mesh) {
  double z = 0.0;
  for (const auto& v : mesh.vertices) z = std::max(z, v.z());
  return z;
}

// OpenCV camera axes looking from `eye` at `target` with the world's +z up in the image.
Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(1) = y;
  pose.linear().col(2) = z;
  pose.translation() = eye;
  return pose;
}

}  // namespace

BenchScene make_bench_scene(const std::string& tool_id, const std::filesystem::path& library,
                            const std::filesystem::path& mesh_file, const std::filesystem::path& hdri, int size_px) {
  const std::filesystem::path model = mesh_file.empty() ? library / tool_id / "model.obj" : mesh_file;
  if (!std::filesystem::exists(model)) {
    throw Error(model.string() + " does not exist; make it with `ttool library add-parametric " + tool_id +
                " --toolset recipes/toolsets/ttool-paper.yaml --library " + library.string() + "` or pass --mesh.");
  }
  TriangleMesh mesh = read_mesh(model);
  const std::filesystem::path brush = model.parent_path() / "brush.txt";
  if (std::filesystem::exists(brush)) read_brush(brush, mesh);
  BenchScene out;
  out.tool_id = tool_id;
  const double radius = max_radius(mesh);
  const double length = length_of(mesh);

  out.scene.environment.map = hdri;
  out.scene.environment.world_from_env =
      render::orient_environment(Eigen::Vector3d::UnitZ(), Eigen::Vector3d(1.0, 0.4, 0.0), 0.0);

  // The bit lies along world x, centred, resting on its flutes; model (x, y, z) → world (y, z, x).
  render::SceneObject bit;
  Eigen::Matrix3d lay;
  lay << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  bit.world_from_model.linear() = lay * Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  bit.world_from_model.translation() = Eigen::Vector3d(-0.5 * length, 0.0, radius);
  out.triangles += mesh.faces.size();
  bit.mesh = std::make_shared<const TriangleMesh>(std::move(mesh));
  bit.material = render::Conductor::steel(0.3f, 0.7f);
  bit.normals = render::ShadingNormals::smooth;
  bit.crease_angle_deg = 50.0f;
  bit.instance_id = 1;
  out.scene.objects.push_back(bit);

  render::SceneObject floor;
  const double half = 3000.0;
  floor.mesh = std::make_shared<const TriangleMesh>(
      render::make_quad({-half, -half, 0.0}, {2.0 * half, 0.0, 0.0}, {0.0, 2.0 * half, 0.0}));
  render::Diffuse lambert;
  lambert.albedo = render::Rgb(0.36f, 0.34f, 0.31f);
  lambert.specular = 0.0f;  // pure Lambert: exactly Blender's Diffuse BSDF
  floor.material = lambert;
  out.triangles += floor.mesh->faces.size();
  out.scene.objects.push_back(floor);

  // From above and in front, so the bit fills about two thirds of the width.
  const double distance = 1.25 * length;
  const Eigen::Vector3d target(0.0, 0.0, 0.6 * radius);
  const Eigen::Vector3d eye = target + distance * Eigen::Vector3d(-0.35, -0.75, 0.56).normalized();
  out.world_from_camera = look_at(eye, target);
  const double f = 1.25 * size_px;
  out.camera = Camera::pinhole(size_px, size_px, f, f, 0.5 * (size_px - 1), 0.5 * (size_px - 1));
  return out;
}

}  // namespace ttool::bench
