// One batch of scenes through one Blender process, read back as RenderOutputs.
#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"
#include "ttool/render/blender_backend.hpp"
#include "ttool/render/blender_export.hpp"
#include "ttool/render/blender_wide_view.hpp"

namespace ttool::render {
namespace {

std::vector<std::uint16_t> labelled_ids(const Scene& scene) {
  std::set<std::uint16_t> ids;
  for (const SceneObject& object : scene.objects) {
    if (object.instance_id != 0) ids.insert(object.instance_id);
  }
  return {ids.begin(), ids.end()};
}

RenderOutput read_frame(const std::filesystem::path& out_dir, const BlenderRenderRequest& request,
                        const WidePinholeView& view) {
  const int w = request.camera.width();
  const int h = request.camera.height();
  WideViewImages images;
  images.rgb = read_blender_rgb(out_dir / (request.name + ".exr"), view.pinhole.width(), view.pinhole.height());
  const std::vector<std::uint16_t> ids =
      request.options.full_object_masks ? labelled_ids(request.scene) : std::vector<std::uint16_t>{};
  if (view.is_identity) {
    images.labels = read_blender_labels(out_dir / (request.name + "_labels.exr"), w, h);
    for (const std::uint16_t id : ids) {
      images.labels.full_masks[id] =
          read_blender_full_mask(out_dir / fmt::format("{}_full{}.exr", request.name, id), w, h, id);
    }
  } else {
    images.labels = read_blender_ray_labels(out_dir / (request.name + "_labels.f32"), w, h);
    for (const std::uint16_t id : ids) {
      images.labels.full_masks[id] = read_blender_ray_full_mask(out_dir / fmt::format("{}_full{}.f32", request.name, id), w, h);
    }
  }
  return remap_wide_view(request.camera, view, images);
}

// One ray file per distinct distorted camera of the batch (recipes use one camera throughout).
std::filesystem::path ray_file_for(const Camera& camera, const std::filesystem::path& dir,
                                   std::vector<std::pair<Camera, std::filesystem::path>>& written) {
  for (const auto& [c, path] : written) {
    if (c == camera) return path;
  }
  const std::vector<float> rays = camera_pixel_rays(camera);
  const std::filesystem::path path = dir / fmt::format("rays{}.f32", written.size());
  std::filesystem::create_directories(dir);
  write_file_atomic(path, std::string(reinterpret_cast<const char*>(rays.data()), rays.size() * sizeof(float)));
  written.emplace_back(camera, path);
  return path;
}

}  // namespace

void render_with_blender(const std::vector<BlenderRenderRequest>& requests, const BlenderBatchOptions& options,
                         const std::function<void(std::size_t, RenderOutput&&)>& on_output) {
  const BlenderBatchResult result = render_with_blender_until_failure(requests, options, on_output);
  if (!result.failure.empty()) throw Error(result.failure);
}

BlenderBatchResult render_with_blender_until_failure(const std::vector<BlenderRenderRequest>& requests,
                                                     const BlenderBatchOptions& options,
                                                     const std::function<void(std::size_t, RenderOutput&&)>& on_output) {
  BlenderBatchResult result;
  if (requests.empty()) return result;
  if (options.work_dir.empty()) throw Error("BlenderBatchOptions::work_dir is empty; give a scratch folder.");
  find_blender();  // before any work: a missing Blender says how to install it
  std::filesystem::remove_all(options.work_dir);
  BlenderJob job;
  job.threads = options.threads;
  std::vector<WidePinholeView> views;
  std::vector<std::pair<Camera, std::filesystem::path>> ray_files;
  for (const BlenderRenderRequest& request : requests) {
    const WidePinholeView view = wide_pinhole_view(request.camera);
    BlenderSceneJob scene_job;
    scene_job.scene = request.scene;
    scene_job.options = request.options;
    BlenderFrame frame;
    frame.name = request.name;
    frame.camera = view.pinhole;
    frame.world_from_camera = request.scene.world_from_camera;
    frame.seed = request.seed;
    frame.samples_per_pixel = request.options.samples_per_pixel;
    BlenderLabelPass labels;
    labels.camera = view.pinhole;
    if (!view.is_identity) {
      labels.rays = ray_file_for(request.camera, options.work_dir / "job", ray_files);
      labels.rays_width = request.camera.width();
      labels.rays_height = request.camera.height();
    }
    if (request.options.full_object_masks) labels.full_mask_ids = labelled_ids(request.scene);
    frame.labels = labels;
    scene_job.frames.push_back(frame);
    job.scenes.push_back(std::move(scene_job));
    views.push_back(view);
  }
  const std::filesystem::path job_json = write_blender_job(job, options.work_dir / "job");
  const std::filesystem::path out_dir = options.work_dir / "out";
  const BlenderRunReport report = run_blender_until_failure(job_json, out_dir);
  result.log = report.log;
  // The log lists frames in job order, and a frame is logged only after all its passes.
  for (std::size_t i = 0; i < report.frames.size() && i < requests.size(); ++i) {
    on_output(i, read_frame(out_dir, requests[i], views[i]));
    result.finished = i + 1;
  }
  result.failure = report.failure;
  if (result.failure.empty() && !options.keep_work_dir) std::filesystem::remove_all(options.work_dir);
  return result;
}

}  // namespace ttool::render
