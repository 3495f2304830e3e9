#include "ray_rates.hpp"

#include <tbb/global_control.h>

#include <algorithm>
#include <ctime>
#include <vector>

#include "path_tracer.hpp"
#include "render_image_internal.hpp"

namespace ttool::bench {
namespace {

using render::Hit;
using render::Ray;
using render::RayKind;

class RayRecorder final : public render::RayObserver {
 public:
  void traced(const Ray& ray, RayKind kind) override {
    rays.push_back(ray);
    kinds.push_back(kind);
  }
  std::vector<Ray> rays;
  std::vector<RayKind> kinds;
};

double cpu_now() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// CPU time, not wall time: the machine may be shared, and all of this runs on one thread.
template <typename F>
double seconds_of(F&& work) {
  const double start = cpu_now();
  work();
  return cpu_now() - start;
}

bool occluded1(RTCScene scene, const Ray& ray) {
  RTCRay r;
  render::fill_ray(r, ray);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcOccluded1(scene, &context, &r);
  return r.tfar < 0.0f;
}

int occluded16(RTCScene scene, const Ray* rays, int count) {
  RTCRay16 packet;
  alignas(64) int valid[16];
  for (int i = 0; i < 16; ++i) {
    const Ray& ray = rays[std::min(i, count - 1)];
    valid[i] = i < count ? -1 : 0;
    packet.org_x[i] = ray.origin.x();
    packet.org_y[i] = ray.origin.y();
    packet.org_z[i] = ray.origin.z();
    packet.dir_x[i] = ray.direction.x();
    packet.dir_y[i] = ray.direction.y();
    packet.dir_z[i] = ray.direction.z();
    packet.tnear[i] = ray.t_near;
    packet.tfar[i] = ray.t_far;
    packet.time[i] = 0.0f;
    packet.mask[i] = 0xFFFFFFFFu;
    packet.id[i] = static_cast<unsigned>(i);
    packet.flags[i] = 0;
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcOccluded16(valid, scene, &context, &packet);
  int blocked = 0;
  for (int i = 0; i < count; ++i) blocked += packet.tfar[i] < 0.0f;
  return blocked;
}

}  // namespace

RayRates measure_ray_rates(const render::PreparedScene& scene, const render::RayTable& table,
                           const Eigen::Isometry3d& world_from_camera, const render::RenderOptions& options,
                           std::uint64_t seed, int repeats) {
  tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  RayRates out;
  out.render_seconds = 1e30;
  for (int r = 0; r < repeats; ++r) {
    out.render_seconds = std::min(out.render_seconds, seconds_of([&] {
                                    render::render_image(scene, table, world_from_camera, seed, options);
                                  }));
  }
  RayRecorder recorder;
  render::render_image_observed(scene, table, world_from_camera, seed, options, &recorder);
  out.rays = recorder.rays.size();
  for (RayKind k : recorder.kinds) {
    out.camera_rays += k == RayKind::camera;
    out.extension_rays += k == RayKind::extension;
    out.shadow_rays += k == RayKind::shadow;
  }

  RTCScene embree = scene.impl().scene.get();
  const render::PathTracer tracer(scene.impl(), options);
  volatile int sink = 0;
  out.single_seconds = 1e30;
  out.packet_seconds = 1e30;
  // Packets hold consecutive rays of one kind, in the order the renderer traced them.
  std::vector<Ray> pending[3];
  for (auto& p : pending) p.reserve(16);
  std::vector<Hit> hits(16);
  for (int r = 0; r < repeats; ++r) {
    out.single_seconds = std::min(out.single_seconds, seconds_of([&] {
      int blocked = 0;
      for (std::size_t i = 0; i < recorder.rays.size(); ++i) {
        if (recorder.kinds[i] == RayKind::shadow) {
          blocked += occluded1(embree, recorder.rays[i]);
        } else {
          blocked += render::PathTracer::intersect(embree, recorder.rays[i]).object;
        }
      }
      sink = sink + blocked;
    }));
    out.packet_seconds = std::min(out.packet_seconds, seconds_of([&] {
      int blocked = 0;
      auto flush = [&](int kind) {
        auto& p = pending[kind];
        if (p.empty()) return;
        if (kind == static_cast<int>(RayKind::shadow)) {
          blocked += occluded16(embree, p.data(), static_cast<int>(p.size()));
        } else {
          tracer.intersect_packet(p.data(), hits.data(), static_cast<int>(p.size()), 16);
          blocked += hits[0].object;
        }
        p.clear();
      };
      for (std::size_t i = 0; i < recorder.rays.size(); ++i) {
        const int kind = static_cast<int>(recorder.kinds[i]);
        pending[kind].push_back(recorder.rays[i]);
        if (pending[kind].size() == 16) flush(kind);
      }
      for (int k = 0; k < 3; ++k) flush(k);
      sink = sink + blocked;
    }));
  }
  return out;
}

}  // namespace ttool::bench
