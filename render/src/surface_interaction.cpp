#include "surface_interaction.hpp"

#include <cmath>

namespace ttool::render {
namespace {

// A shading normal may face away from the viewer although the facet faces it (interpolated
// normals on silhouettes); tilting it just enough towards the viewer avoids black fringes.
Eigen::Vector3f facing_viewer(const Eigen::Vector3f& n, const Eigen::Vector3f& wo) {
  constexpr float kMinCos = 0.02f;
  const float c = n.dot(wo);
  if (c >= kMinCos) return n;
  return (n + (kMinCos - c) * wo).normalized();
}

Eigen::Vector3f any_perpendicular(const Eigen::Vector3f& n) {
  const Eigen::Vector3f helper = std::abs(n.x()) < 0.9f ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitY();
  return n.cross(helper).normalized();
}

}  // namespace

Interaction make_interaction(const PreparedObject& object, const Hit& hit, const Eigen::Vector3f& ray_direction) {
  const Eigen::Vector3i& f = object.mesh->faces[hit.primitive];
  const float w0 = 1.0f - hit.u - hit.v;
  const float w1 = hit.u;
  const float w2 = hit.v;
  Interaction it;
  it.object = &object;
  it.position = w0 * object.vertices[f[0]] + w1 * object.vertices[f[1]] + w2 * object.vertices[f[2]];
  it.front_normal = object.face_normals[hit.primitive];
  const Eigen::Vector3f wo = -ray_direction;
  Eigen::Vector3f n = it.front_normal;
  Eigen::Vector3f ns = n;
  if (!object.corner_normals.empty()) {
    const std::size_t c = static_cast<std::size_t>(hit.primitive) * 3;
    ns = (w0 * object.corner_normals[c] + w1 * object.corner_normals[c + 1] + w2 * object.corner_normals[c + 2])
             .normalized();
  }
  // Surfaces are two-sided: shade the side the ray arrived on.
  if (n.dot(wo) < 0.0f) {
    n = -n;
    ns = -ns;
  }
  it.geometric_normal = n;
  it.normal = facing_viewer(ns, wo);
  Eigen::Vector3f t = object.fallback_brush;
  if (!object.brush.empty()) t = w0 * object.brush[f[0]] + w1 * object.brush[f[1]] + w2 * object.brush[f[2]];
  t -= it.normal * it.normal.dot(t);
  const float length = t.norm();
  it.tangent = length > 1e-6f ? Eigen::Vector3f(t / length) : any_perpendicular(it.normal);
  it.bitangent = it.normal.cross(it.tangent);
  // Float rounding of the hit point grows with the coordinates' magnitude.
  it.offset = 1e-4f + 2e-6f * std::max(object.extent, it.position.cwiseAbs().maxCoeff());
  const TriangleMesh& mesh = *object.mesh;
  const Eigen::Vector3d p_model = static_cast<double>(w0) * mesh.vertices[f[0]] +
                                  static_cast<double>(w1) * mesh.vertices[f[1]] +
                                  static_cast<double>(w2) * mesh.vertices[f[2]];
  it.properties = object.bsdf->at(SurfacePoint{p_model.cast<float>()});
  return it;
}

}  // namespace ttool::render
