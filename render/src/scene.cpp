#include "ttool/render/scene.hpp"

#include <cmath>

#include "ttool/core/error.hpp"
#include "ttool/render/shapes.hpp"

namespace ttool::render {

Eigen::Matrix3d orient_environment(const Eigen::Vector3d& up_world, const Eigen::Vector3d& toward_world,
                                   double yaw_deg) {
  if (up_world.norm() <= 0.0) throw Error("orient_environment needs a non-zero up direction.");
  const Eigen::Vector3d z = up_world.normalized();
  Eigen::Vector3d x = toward_world - z * z.dot(toward_world);
  if (x.norm() < 1e-9) x = z.unitOrthogonal();
  x.normalize();
  const Eigen::Matrix3d yaw = Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, z).toRotationMatrix();
  x = yaw * x;
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = z.cross(x);
  r.col(2) = z;
  return r;
}

void Scene::add_area_light(const Eigen::Vector3d& corner_mm, const Eigen::Vector3d& edge_u_mm,
                           const Eigen::Vector3d& edge_v_mm, const Rgb& radiance) {
  SceneObject light;
  light.mesh = std::make_shared<const TriangleMesh>(make_quad(corner_mm, edge_u_mm, edge_v_mm));
  light.material = Emitter{radiance, false};
  light.instance_id = 0;
  objects.push_back(std::move(light));
}

}  // namespace ttool::render
