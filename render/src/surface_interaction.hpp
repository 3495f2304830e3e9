#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "path_tracer.hpp"

namespace ttool::render {

// A hit prepared for shading: position, normals, the brush-aligned shading frame and the
// material's look at that point.
struct Interaction {
  const PreparedObject* object = nullptr;
  Eigen::Vector3f position;
  Eigen::Vector3f geometric_normal;  // unit, on the side the ray came from
  Eigen::Vector3f front_normal;      // unit, counter-clockwise side (emitters emit this way)
  Eigen::Vector3f tangent;           // shading frame: along the brush
  Eigen::Vector3f bitangent;         // across the brush
  Eigen::Vector3f normal;            // shading normal
  float offset = 0.0f;               // ray origin offset that clears this surface
  SurfaceProperties properties;

  Eigen::Vector3f to_local(const Eigen::Vector3f& w) const { return {w.dot(tangent), w.dot(bitangent), w.dot(normal)}; }
  Eigen::Vector3f to_world(const Eigen::Vector3f& l) const {
    return l.x() * tangent + l.y() * bitangent + l.z() * normal;
  }
  // A point just off the surface on the side `direction` leaves towards.
  Eigen::Vector3f spawn_point(const Eigen::Vector3f& direction) const {
    return position + (direction.dot(geometric_normal) >= 0.0f ? offset : -offset) * geometric_normal;
  }
};

Interaction make_interaction(const PreparedObject& object, const Hit& hit, const Eigen::Vector3f& ray_direction);

}  // namespace ttool::render
