#include <filesystem>
#include <type_traits>

#include "ttool/render/blender_export.hpp"

namespace ttool::render {
namespace {

nlohmann::json rgb_json(const Rgb& c) { return nlohmann::json::array({c[0], c[1], c[2]}); }
nlohmann::json vector_json(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

nlohmann::json conductor_json(const Conductor& c) {
  return {{"shader", "principled"},
          {"base_color", rgb_json(conductor_normal_reflectance(c))},
          {"metallic", 1.0},
          {"specular", 0.5},
          {"roughness", c.roughness},
          {"anisotropic", c.anisotropic},
          // Our larger roughness lies across the brush; Blender's (αx = α / aspect) along the
          // tangent. A quarter turn about the normal puts Blender's tangent across the brush.
          {"anisotropic_rotation", 0.25},
          {"tangent", "brush"},
          {"source", {{"type", "conductor"}, {"eta", rgb_json(c.eta)}, {"k", rgb_json(c.k)}}},
          {"approximations",
           nlohmann::json::array({"Principled metallic Fresnel from the normal-incidence colour instead of the "
                                  "exact complex-IOR Fresnel"})}};
}

nlohmann::json diffuse_json(const Diffuse& d) {
  nlohmann::json out;
  auto approximations = nlohmann::json::array();
  Rgb colour = d.albedo;
  if (d.wood) {
    colour = 0.5f * (d.wood->earlywood + d.wood->latewood);
    approximations.push_back("procedural wood grain replaced by the mean of earlywood and latewood");
  }
  if (d.specular <= 0.0f) {
    // Pure Lambert: Blender's Diffuse BSDF at roughness 0 is exactly that.
    out = {{"shader", "diffuse"}, {"base_color", rgb_json(colour)}};
  } else {
    out = {{"shader", "principled"}, {"base_color", rgb_json(colour)}, {"metallic", 0.0},
           {"specular", d.specular},  {"roughness", d.roughness}};
    approximations.push_back("Principled diffuse and specular layering instead of our coat over Lambert");
  }
  if (!d.wood && !d.texture.path.empty()) {
    out["base_color_texture"] = {{"path", std::filesystem::absolute(d.texture.path).lexically_normal().string()},
                                 {"origin_mm", vector_json(d.texture.origin_mm)},
                                 {"u_axis_mm", vector_json(d.texture.u_axis_mm)},
                                 {"v_axis_mm", vector_json(d.texture.v_axis_mm)}};
  }
  out["source"] = {{"type", "diffuse"}};
  out["approximations"] = approximations;
  return out;
}

nlohmann::json painted_json(const PaintedMetal& p) {
  nlohmann::json out = {{"shader", "principled"}, {"base_color", rgb_json(p.paint)}, {"metallic", 0.0},
                        {"specular", p.specular}, {"roughness", p.roughness}, {"source", {{"type", "painted_metal"}}}};
  auto approximations =
      nlohmann::json::array({"Principled diffuse and specular layering instead of our coat over Lambert"});
  if (p.wear > 0.0f) approximations.push_back("paint wear left out: the bare metal does not show");
  out["approximations"] = approximations;
  return out;
}

nlohmann::json emitter_json(const Emitter& e) {
  return {{"shader", "emission"},
          {"color", rgb_json(e.radiance)},
          {"two_sided", e.two_sided},
          {"source", {{"type", "emitter"}}},
          {"approximations", nlohmann::json::array()}};
}

}  // namespace

Rgb conductor_normal_reflectance(const Conductor& c) {
  const Rgb n = c.eta;
  const Rgb k = c.k;
  return ((n - 1.0f).square() + k.square()) / ((n + 1.0f).square() + k.square());
}

nlohmann::json blender_material(const MaterialDesc& material) {
  return std::visit(
      [](const auto& m) -> nlohmann::json {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, Conductor>) {
          return conductor_json(m);
        } else if constexpr (std::is_same_v<T, Diffuse>) {
          return diffuse_json(m);
        } else if constexpr (std::is_same_v<T, PaintedMetal>) {
          return painted_json(m);
        } else {
          return emitter_json(m);
        }
      },
      material);
}

}  // namespace ttool::render
