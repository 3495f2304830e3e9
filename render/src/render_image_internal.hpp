#pragma once
// render_image with a ray observer, for measurements (tests/bench/render). The public
// render_image calls this with no observer.
#include "path_tracer.hpp"
#include "ttool/render/render.hpp"

namespace ttool::render {

// As render_image; `observer` (may be null) sees every ray traced, from the rendering threads.
RenderOutput render_image_observed(const PreparedScene& scene, const RayTable& rays,
                                   const Eigen::Isometry3d& world_from_camera, std::uint64_t seed,
                                   const RenderOptions& options, RayObserver* observer);

}  // namespace ttool::render
