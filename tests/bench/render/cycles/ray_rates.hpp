#pragma once
// Our renderer's ray rate against Embree's raw intersection rate on exactly the rays it traces.
#include <cstdint>

#include "ttool/render/prepared_scene.hpp"
#include "ttool/render/ray_table.hpp"
#include "ttool/render/render.hpp"

namespace ttool::bench {

struct RayRates {
  std::size_t rays = 0;  // camera + extension + shadow rays of one render
  std::size_t camera_rays = 0;
  std::size_t extension_rays = 0;
  std::size_t shadow_rays = 0;
  // CPU seconds on one thread, best of the repeats:
  double render_seconds = 0.0;   // the whole render
  double single_seconds = 0.0;   // the same rays through rtcIntersect1 / rtcOccluded1, one thread
  double packet_seconds = 0.0;   // the same rays, 16 of a kind at a time, rtcIntersect16 / rtcOccluded16
  double ours() const { return rays / render_seconds; }
  double raw_single() const { return rays / single_seconds; }
  double raw_packet() const { return rays / packet_seconds; }
};

// Renders once on one thread while recording every ray, then traces the recorded rays alone.
RayRates measure_ray_rates(const render::PreparedScene& scene, const render::RayTable& rays,
                           const Eigen::Isometry3d& world_from_camera, const render::RenderOptions& options,
                           std::uint64_t seed, int repeats);

}  // namespace ttool::bench
