#pragma once
// The Blender backend: scenes rendered by Cycles in one headless Blender process per batch,
// returned as the same RenderOutput our Embree renderer gives (linear RGB, instance mask, depth,
// valid field, full silhouettes), so that the dataset writers cannot tell them apart except by
// the pixels. docs/blender-backend.md.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "ttool/core/camera.hpp"
#include "ttool/render/render.hpp"
#include "ttool/render/scene.hpp"

namespace ttool::render {

struct BlenderRenderRequest {
  std::string name;  // file stem in the work folder and what errors call the image
  Scene scene;       // scene.world_from_camera is the camera pose
  Camera camera = Camera::pinhole(1, 1, 1.0, 1.0, 0.0, 0.0);  // any model (blender_wide_view.hpp)
  std::uint64_t seed = 0;
  // samples_per_pixel, max_bounces, the indirect clamp, full_object_masks as for render_image;
  // the Embree-only settings (packets, tiles, Russian roulette start) do not apply.
  RenderOptions options;
};

struct BlenderBatchOptions {
  std::filesystem::path work_dir;  // job, EXRs and Blender's log; emptied first, removed on success
  int threads = 0;                 // Cycles CPU threads; 0: all cores
  bool keep_work_dir = false;      // keep the job and EXRs after success (debugging, the docs image)
};

// Renders every request in one Blender process, then calls on_output(index, output) for each in
// order. When Blender crashes, on_output is still called for every request that finished before
// it, then ttool::Error names the request it stopped at and Blender's log (kept in work_dir).
void render_with_blender(const std::vector<BlenderRenderRequest>& requests, const BlenderBatchOptions& options,
                         const std::function<void(std::size_t, RenderOutput&&)>& on_output);

struct BlenderBatchResult {
  std::size_t finished = 0;      // requests delivered to on_output
  std::string failure;           // empty, or why Blender stopped (the message the above throws)
  std::filesystem::path log;     // Blender's stdout and stderr
};
// The same without the throw, for callers that name the failed image in their own terms.
BlenderBatchResult render_with_blender_until_failure(const std::vector<BlenderRenderRequest>& requests,
                                                     const BlenderBatchOptions& options,
                                                     const std::function<void(std::size_t, RenderOutput&&)>& on_output);

// Reading Cycles' files back (docs/formats/blender-job.md). Throw ttool::Error naming the file.
// <name>.exr: linear RGB, 3 floats per pixel, row 0 at the top.
std::vector<float> read_blender_rgb(const std::filesystem::path& exr, int width, int height);
// <name>_labels.exr: instance_mask (IndexOB) and depth_z (Depth, 0 where the ray escapes).
RenderOutput read_blender_labels(const std::filesystem::path& exr, int width, int height);
// <name>_full<id>.exr: 1 where IndexOB is `instance_id`.
std::vector<std::uint8_t> read_blender_full_mask(const std::filesystem::path& exr, int width, int height,
                                                 std::uint16_t instance_id);
// The ray-cast labels: <name>_labels.f32 (object index, depth_z in mm per pixel) and
// <name>_full<id>.f32 (1 or 0 per pixel).
RenderOutput read_blender_ray_labels(const std::filesystem::path& f32, int width, int height);
std::vector<std::uint8_t> read_blender_ray_full_mask(const std::filesystem::path& f32, int width, int height);
// The unit camera-frame ray of every pixel centre of `camera` ((0, 0, 0) outside its valid field),
// as BlenderLabelPass::rays expects.
std::vector<float> camera_pixel_rays(const Camera& camera);

}  // namespace ttool::render
