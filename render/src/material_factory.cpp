#include <type_traits>

#include "materials.hpp"

namespace ttool::render {

SurfaceProperties Bsdf::at(const SurfacePoint&) const { return {}; }

std::unique_ptr<Bsdf> make_bsdf(const MaterialDesc& desc) {
  return std::visit(
      [](const auto& m) -> std::unique_ptr<Bsdf> {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, Conductor>) return make_conductor_bsdf(m);
        if constexpr (std::is_same_v<T, Diffuse>) return make_diffuse_bsdf(m);
        if constexpr (std::is_same_v<T, PaintedMetal>) return make_painted_metal_bsdf(m);
        if constexpr (std::is_same_v<T, Emitter>) return make_emitter_bsdf(m);
      },
      desc);
}

}  // namespace ttool::render
