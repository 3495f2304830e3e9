#pragma once
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <vector>

#include "ttool/core/camera.hpp"
#include "ttool/render/prepared_scene.hpp"
#include "ttool/render/ray_table.hpp"
#include "ttool/render/scene.hpp"

namespace ttool::render {

struct RenderOptions {
  int samples_per_pixel = 64;
  // Path length in surface interactions. Brushed metal seen in brushed metal needs several
  // glossy bounces (BlenderProc's default of 0 glossy bounces turns metal black).
  int max_bounces = 12;
  // Paths may end at random from this bounce on, weighted to stay unbiased.
  int russian_roulette_from = 4;
  // > 0: clamps each contribution that reached the camera over more than one surface
  // interaction (removes fireflies, adds a little bias); direct light at the first hit, found by
  // light or by BSDF sampling, is never clamped, as in Cycles. 10 is Cycles' default "Clamp
  // Indirect". 0: off.
  float max_indirect_luminance = 10.0f;
  // What max_indirect_luminance is compared with: the contribution's luminance, or the sum of
  // its R, G and B, which is what Blender Cycles' "Clamp Indirect" limits (use this to match it).
  enum class ClampMeasure { luminance, rgb_sum };
  ClampMeasure clamp_measure = ClampMeasure::luminance;
  // Primary rays are traced in Embree packets of this size (1, 4, 8 or 16; the samples of one
  // pixel share a packet); bounces use single rays. docs/renderer.md has the measurements.
  int primary_packet_size = 16;
  // Also compute every labelled object's silhouette ignoring occluders (BOP's mask vs
  // mask_visib). One extra ray per pixel per labelled object.
  bool full_object_masks = false;
  int tile_size = 16;
};

// Everything the renderer measures for one image. Per-pixel arrays are row-major, width × height,
// row 0 at the top. Masks and depth come from the ray through each pixel centre, so they agree
// with each other exactly; colour is the mean over samples spread across the pixel.
struct RenderOutput {
  int width = 0;
  int height = 0;
  std::vector<float> rgb;                    // linear radiance, 3 per pixel
  std::vector<std::uint16_t> instance_mask;  // id of the first object hit, 0 for none/unlabelled
  std::vector<float> depth_z;                // mm along the optical axis; 0 where nothing is hit
  std::vector<float> depth_ray;              // mm along the ray from the camera centre; 0 likewise
  std::vector<std::uint8_t> valid;           // 1 inside the camera's valid field, 0 outside
  // With full_object_masks: instance id → 1 where the object would be seen with nothing in front.
  std::map<std::uint16_t, std::vector<std::uint8_t>> full_masks;

  // 1 where `instance_id` is the first surface hit, else 0.
  std::vector<std::uint8_t> visible_mask(std::uint16_t instance_id) const;
};

// Renders one image. The result is a function of (scene, camera, pose, seed, options) only:
// byte-identical for any thread count or tile order.
RenderOutput render_image(const PreparedScene& scene, const RayTable& rays, const Eigen::Isometry3d& world_from_camera,
                          std::uint64_t seed, const RenderOptions& options);
// The camera pose stored in the scene (Scene::world_from_camera).
RenderOutput render_image(const PreparedScene& scene, const RayTable& rays, std::uint64_t seed,
                          const RenderOptions& options);
// One-off convenience: prepares the scene and the ray table, then renders.
RenderOutput render_image(const Scene& scene, const Camera& camera, std::uint64_t seed, const RenderOptions& options);

}  // namespace ttool::render
