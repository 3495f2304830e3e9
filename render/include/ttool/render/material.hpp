#pragma once
// Material descriptions: plain parameters a scene is built from. They mirror Blender's
// Principled BSDF inputs where one exists, so another backend can be driven from the same scene.
// docs/renderer.md gives the equations and the sources of the optical constants.
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <variant>

#include "ttool/render/color.hpp"

namespace ttool::render {

// A rough metal: anisotropic GGX with the exact conductor Fresnel term of a complex index of
// refraction eta + i k per RGB channel. Roughness and anisotropy follow the Principled BSDF:
// alpha = roughness², aspect = sqrt(1 − 0.9 anisotropic); the roughness across the brush is
// alpha / aspect and along it alpha · aspect, so highlights stretch across the brush lines as on
// ground or turned steel. (In Blender the tangent must therefore be the across-brush direction.)
struct Conductor {
  Rgb eta{2.9114f, 2.9497f, 2.5845f};
  Rgb k{3.0893f, 2.9318f, 2.7670f};
  float roughness = 0.3f;
  float anisotropic = 0.0f;  // 0 isotropic … 1 strongly brushed

  float alpha_across_brush() const;
  float alpha_along_brush() const;

  // Iron (Fe) constants for tool steel; chromium (Cr) for chrome plating; aluminium (Al).
  static Conductor steel(float roughness, float anisotropic);
  static Conductor chrome(float roughness, float anisotropic);
  static Conductor aluminium(float roughness, float anisotropic);
};

// A colour image laid on the surface by planar projection in the model frame: texture
// coordinate u = (p − origin)·u_axis / |u_axis|², likewise v, repeated outside [0, 1). The axes'
// lengths are the size of one texture tile in mm. v = 0 is the image's top row.
struct TextureMap {
  std::filesystem::path path;
  Eigen::Vector3d origin_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d u_axis_mm = Eigen::Vector3d(100.0, 0.0, 0.0);
  Eigen::Vector3d v_axis_mm = Eigen::Vector3d(0.0, 100.0, 0.0);
};

// Procedural timber: growth rings around a pith line, distorted by smooth noise, with fine
// fibre streaks along the grain. A function of the model-frame position only, fixed by `seed`.
struct WoodGrain {
  Rgb earlywood{0.62f, 0.45f, 0.28f};
  Rgb latewood{0.38f, 0.23f, 0.12f};
  Eigen::Vector3d pith_point_mm = Eigen::Vector3d(0.0, -150.0, 0.0);
  Eigen::Vector3d grain_direction = Eigen::Vector3d::UnitX();  // along the fibres (the pith)
  float ring_spacing_mm = 4.0f;
  float ring_distortion = 0.5f;  // ring wobble, in ring spacings
  float streak_strength = 0.12f;
  std::uint32_t seed = 1;
};

// A dielectric surface: Lambertian base (colour, texture or wood) under a GGX specular layer
// with the dielectric Fresnel term. specular = 0 turns the layer off (pure Lambert).
// specular and roughness mean what they do in the Principled BSDF (F0 = 0.08 specular).
struct Diffuse {
  Rgb albedo{0.5f, 0.5f, 0.5f};
  TextureMap texture;             // replaces albedo when texture.path is not empty
  std::optional<WoodGrain> wood;  // replaces albedo and texture
  float specular = 0.5f;
  float roughness = 0.6f;
};

// Painted or lacquered metal: a coloured diffuse paint under a glossy dielectric coat. `wear`
// (0 … 1) is the approximate fraction of the surface where the paint is worn through to
// `bare_metal`, in blotches of about `wear_scale_mm`.
struct PaintedMetal {
  Rgb paint{0.6f, 0.05f, 0.04f};
  float specular = 0.5f;
  float roughness = 0.25f;
  float wear = 0.0f;
  float wear_scale_mm = 3.0f;
  std::uint32_t wear_seed = 1;
  Conductor bare_metal = Conductor::steel(0.35f, 0.5f);
};

// A light-emitting surface (an area light): constant radiance, in the same linear units as the
// environment map's pixels, from the front face (the counter-clockwise side) unless two_sided.
// It reflects nothing.
struct Emitter {
  Rgb radiance{10.0f, 10.0f, 10.0f};
  bool two_sided = false;
};

using MaterialDesc = std::variant<Conductor, Diffuse, PaintedMetal, Emitter>;

}  // namespace ttool::render
