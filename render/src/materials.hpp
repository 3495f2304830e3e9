#pragma once
// Constructors of the run-time materials, one source file each.
#include <memory>

#include "ttool/render/bsdf.hpp"

namespace ttool::render {

std::unique_ptr<Bsdf> make_conductor_bsdf(const Conductor& desc);
std::unique_ptr<Bsdf> make_diffuse_bsdf(const Diffuse& desc);
std::unique_ptr<Bsdf> make_painted_metal_bsdf(const PaintedMetal& desc);
std::unique_ptr<Bsdf> make_emitter_bsdf(const Emitter& desc);

}  // namespace ttool::render
