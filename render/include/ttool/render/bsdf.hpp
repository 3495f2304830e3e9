#pragma once
// The run-time form of a material. Directions are unit vectors in the local shading frame
// (x along the brush, y across it, z the shading normal); wo points towards the viewer, wi
// towards the light.
#include <Eigen/Core>
#include <memory>
#include <optional>

#include "ttool/render/color.hpp"
#include "ttool/render/material.hpp"

namespace ttool::render {

// Where a surface was hit, for textures and procedural patterns.
struct SurfacePoint {
  Eigen::Vector3f position_model;  // mm, in the object's model frame
};

// What a material looks like at one point, looked up once per hit.
struct SurfaceProperties {
  Rgb albedo{1.0f, 1.0f, 1.0f};
  bool bare_metal = false;  // PaintedMetal: the paint is worn through here
};

struct BsdfSample {
  Eigen::Vector3f wi;
  Rgb weight;  // f · cos(theta_i) / pdf
  float pdf;   // per unit solid angle of wi
};

class Bsdf {
 public:
  virtual ~Bsdf() = default;
  virtual SurfaceProperties at(const SurfacePoint& point) const;
  // f(wo, wi) · cos(theta_i); zero when either direction is below the surface.
  virtual Rgb eval(const SurfaceProperties& props, const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const = 0;
  // The density sample() draws wi with.
  virtual float pdf(const SurfaceProperties& props, const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const = 0;
  // Draws wi from three uniform numbers; nullopt when the drawn direction carries no light.
  virtual std::optional<BsdfSample> sample(const SurfaceProperties& props, const Eigen::Vector3f& wo,
                                           const Eigen::Vector3f& u) const = 0;
  // Non-null for emitters, which reflect nothing.
  virtual const Emitter* emitter() const { return nullptr; }
};

// Builds the run-time material; loads textures (throws ttool::Error naming an unreadable file).
std::unique_ptr<Bsdf> make_bsdf(const MaterialDesc& desc);

}  // namespace ttool::render
