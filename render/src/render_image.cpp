#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <string>
#include <vector>

#include "path_tracer.hpp"
#include "render_image_internal.hpp"
#include "ttool/core/error.hpp"
#include "ttool/render/render.hpp"

namespace ttool::render {
namespace {

void check_options(const RenderOptions& options) {
  if (options.samples_per_pixel < 1) {
    throw Error("RenderOptions::samples_per_pixel must be at least 1; got " +
                std::to_string(options.samples_per_pixel) + ".");
  }
  if (options.max_bounces < 0) throw Error("RenderOptions::max_bounces must not be negative.");
  if (options.tile_size < 1) throw Error("RenderOptions::tile_size must be at least 1.");
  const int p = options.primary_packet_size;
  if (p != 1 && p != 4 && p != 8 && p != 16) {
    throw Error("RenderOptions::primary_packet_size must be 1, 4, 8 or 16; got " + std::to_string(p) + ".");
  }
}

struct CameraFrame {
  Eigen::Matrix3f rotation;
  Eigen::Vector3f centre;
};

// Geometry channels from the pixel-centre ray.
void render_pixel_geometry(const PathTracer& tracer, const PreparedScene::Impl& scene, const RayTable& rays,
                           const CameraFrame& frame, int x, int y, RenderOutput& out) {
  const std::size_t i = static_cast<std::size_t>(y) * out.width + x;
  const Eigen::Vector3f ray_camera = rays.centre_ray(x, y);
  const Hit hit = tracer.intersect(Ray{frame.centre, frame.rotation * ray_camera, 0.0f, 1e30f}, RayKind::camera);
  if (hit.object < 0) return;
  out.instance_mask[i] = scene.objects[hit.object].instance_id;
  out.depth_ray[i] = hit.t;
  out.depth_z[i] = hit.t * ray_camera.z();
}

void render_pixel_colour(const PathTracer& tracer, const RayTable& rays, const CameraFrame& frame, std::uint64_t seed,
                         const RenderOptions& options, int x, int y, RenderOutput& out) {
  const std::size_t pixel = static_cast<std::size_t>(y) * out.width + x;
  const int batch = options.primary_packet_size;
  Ray batch_rays[16];
  Hit batch_hits[16];
  SampleStream batch_streams[16];
  EnvironmentLight::PendingSample batch_lights[16];
  Rgb sum = Rgb::Zero();
  int used = 0;
  int s = 0;
  while (s < options.samples_per_pixel) {
    int count = 0;
    for (; s < options.samples_per_pixel && count < batch; ++s) {
      SampleStream rng(seed, pixel, static_cast<std::uint64_t>(s));
      // The stream's first pair places the sample in the pixel.
      const Eigen::Vector2f u = rng.next2();
      const auto ray_camera = rays.ray(x, y, Eigen::Vector2d(u.x() - 0.5, u.y() - 0.5));
      if (!ray_camera) continue;
      batch_rays[count] = Ray{frame.centre, frame.rotation * *ray_camera, 0.0f, 1e30f};
      batch_lights[count] = tracer.begin_light_sample(rng);
      batch_streams[count] = rng;
      ++count;
    }
    if (count == 0) continue;
    if (batch == 1) {
      batch_hits[0] = tracer.intersect(batch_rays[0], RayKind::camera);
    } else {
      tracer.intersect_packet(batch_rays, batch_hits, count, batch);
    }
    for (int k = 0; k < count; ++k) {
      sum += tracer.radiance(batch_rays[k], batch_hits[k], batch_streams[k], batch_lights[k]);
      ++used;
    }
  }
  if (used == 0) {
    // Every sub-pixel position fell outside the valid field (the pixel straddles its edge):
    // the centre ray, which is valid, gives the colour.
    const Ray ray{frame.centre, frame.rotation * rays.centre_ray(x, y), 0.0f, 1e30f};
    SampleStream rng(seed, pixel, 0);
    rng.next2();
    const EnvironmentLight::PendingSample light = tracer.begin_light_sample(rng);
    sum = tracer.radiance(ray, tracer.intersect(ray, RayKind::camera), rng, light);
    used = 1;
  }
  const Rgb mean = sum / static_cast<float>(used);
  for (int c = 0; c < 3; ++c) out.rgb[pixel * 3 + c] = mean[c];
}

void render_full_masks(const PreparedScene::Impl& scene, const RayTable& rays, const CameraFrame& frame,
                       RenderOutput& out) {
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const std::uint16_t id = scene.objects[o].instance_id;
    if (id == 0) continue;
    RTCScene alone = scene.silhouette_scene(static_cast<int>(o));
    auto& mask = out.full_masks[id];
    mask.resize(static_cast<std::size_t>(out.width) * out.height, 0);
    tbb::parallel_for(tbb::blocked_range<int>(0, out.height), [&](const tbb::blocked_range<int>& rows) {
      for (int y = rows.begin(); y < rows.end(); ++y) {
        for (int x = 0; x < out.width; ++x) {
          if (!rays.valid(x, y)) continue;
          const Ray ray{frame.centre, frame.rotation * rays.centre_ray(x, y), 0.0f, 1e30f};
          if (PathTracer::intersect(alone, ray).object >= 0) mask[static_cast<std::size_t>(y) * out.width + x] = 1;
        }
      }
    });
  }
}

}  // namespace

std::vector<std::uint8_t> RenderOutput::visible_mask(std::uint16_t instance_id) const {
  std::vector<std::uint8_t> mask(instance_mask.size(), 0);
  for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = instance_mask[i] == instance_id && instance_id != 0 ? 1 : 0;
  return mask;
}

RenderOutput render_image(const PreparedScene& scene, const RayTable& rays, const Eigen::Isometry3d& world_from_camera,
                          std::uint64_t seed, const RenderOptions& options) {
  return render_image_observed(scene, rays, world_from_camera, seed, options, nullptr);
}

RenderOutput render_image_observed(const PreparedScene& scene, const RayTable& rays,
                                   const Eigen::Isometry3d& world_from_camera, std::uint64_t seed,
                                   const RenderOptions& options, RayObserver* observer) {
  check_options(options);
  if (!world_from_camera.matrix().allFinite()) {
    throw Error("the camera pose (world_from_camera) is not finite; pass a rigid transform.");
  }
  const PreparedScene::Impl& impl = scene.impl();
  RenderOutput out;
  out.width = rays.width();
  out.height = rays.height();
  const std::size_t n = static_cast<std::size_t>(out.width) * out.height;
  out.rgb.assign(n * 3, 0.0f);
  out.instance_mask.assign(n, 0);
  out.depth_z.assign(n, 0.0f);
  out.depth_ray.assign(n, 0.0f);
  out.valid.assign(n, 0);
  const CameraFrame frame{world_from_camera.rotation().cast<float>(), world_from_camera.translation().cast<float>()};
  const PathTracer tracer(impl, options, observer);
  const int ts = options.tile_size;
  const int tiles_x = (out.width + ts - 1) / ts;
  const int tiles_y = (out.height + ts - 1) / ts;
  tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y, 1), [&](const tbb::blocked_range<int>& range) {
    for (int tile = range.begin(); tile < range.end(); ++tile) {
      const int x0 = (tile % tiles_x) * ts;
      const int y0 = (tile / tiles_x) * ts;
      for (int y = y0; y < std::min(y0 + ts, out.height); ++y) {
        for (int x = x0; x < std::min(x0 + ts, out.width); ++x) {
          if (!rays.valid(x, y)) continue;
          out.valid[static_cast<std::size_t>(y) * out.width + x] = 1;
          render_pixel_geometry(tracer, impl, rays, frame, x, y, out);
          render_pixel_colour(tracer, rays, frame, seed, options, x, y, out);
        }
      }
    }
  });
  if (options.full_object_masks) render_full_masks(impl, rays, frame, out);
  return out;
}

RenderOutput render_image(const PreparedScene& scene, const RayTable& rays, std::uint64_t seed,
                          const RenderOptions& options) {
  return render_image(scene, rays, scene.world_from_camera(), seed, options);
}

RenderOutput render_image(const Scene& scene, const Camera& camera, std::uint64_t seed, const RenderOptions& options) {
  const PreparedScene prepared(scene);
  const RayTable rays(camera);
  return render_image(prepared, rays, scene.world_from_camera, seed, options);
}

}  // namespace ttool::render
