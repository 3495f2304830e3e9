#pragma once
#include <Eigen/Core>

#include "prepared_scene_impl.hpp"
#include "ttool/render/render.hpp"
#include "ttool/render/sample_stream.hpp"

namespace ttool::render {

struct Ray {
  Eigen::Vector3f origin;
  Eigen::Vector3f direction;  // unit
  float t_near = 0.0f;
  float t_far = 1e30f;
};

enum class RayKind : unsigned char {
  camera,     // from the camera: pixel centres and antialiasing samples
  extension,  // a path's next segment after a BSDF sample
  shadow,     // an occlusion test towards a light sample
};

// Sees every ray a PathTracer traces, for measurements (the render benchmark compares our ray
// rate with Embree's raw rate on exactly these rays). Called from the tracing thread; a
// recording observer is meant for single-threaded renders.
class RayObserver {
 public:
  virtual ~RayObserver() = default;
  virtual void traced(const Ray& ray, RayKind kind) = 0;
};

struct Hit {
  int object = -1;  // Embree geometry id = index into PreparedScene::Impl::objects; -1: miss
  int primitive = 0;
  float u = 0.0f;  // barycentrics: p = (1 − u − v) p0 + u p1 + v p2
  float v = 0.0f;
  float t = 0.0f;
};

// Unidirectional path tracing with next-event estimation towards the environment and every area
// light, combined with BSDF sampling by multiple importance sampling (power heuristic).
class PathTracer {
 public:
  PathTracer(const PreparedScene::Impl& scene, const RenderOptions& options, RayObserver* observer = nullptr)
      : scene_(scene), options_(options), observer_(observer) {}

  Hit intersect(const Ray& ray, RayKind kind = RayKind::extension) const {
    if (observer_) observer_->traced(ray, kind);
    return intersect(scene_.scene.get(), ray);
  }
  static Hit intersect(RTCScene scene, const Ray& ray);
  // Traces `count` (≤ packet size) coherent rays with one Embree packet call.
  void intersect_packet(const Ray* rays, Hit* hits, int count, int packet_size) const;

  // Draws the numbers of the environment light sample that a path vertex takes first (a
  // stream's next pair) and starts its table lookups, so that they overlap the traversal of
  // the ray that finds the vertex.
  EnvironmentLight::PendingSample begin_light_sample(SampleStream& rng) const {
    return scene_.environment->begin_sample(rng.next2());
  }

  // Radiance arriving along a camera ray whose first hit is already known; `first_light` is
  // begin_light_sample() of `rng`, called just before the camera ray was traced.
  Rgb radiance(const Ray& camera_ray, const Hit& first_hit, SampleStream& rng,
               const EnvironmentLight::PendingSample& first_light) const;

 private:
  bool occluded(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float t_far) const;

  const PreparedScene::Impl& scene_;
  const RenderOptions& options_;
  RayObserver* observer_;
};

// Our ray as an Embree ray (all mask bits, no motion blur); the benchmarks use it too, so they
// trace exactly the rays the renderer does.
void fill_ray(RTCRay& r, const Ray& ray);

}  // namespace ttool::render
