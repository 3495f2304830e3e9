#include "path_tracer.hpp"

#include <algorithm>
#include <cmath>

#include "surface_interaction.hpp"
#include "ttool/render/microfacet.hpp"

namespace ttool::render {
namespace {

float power_heuristic(float pdf_a, float pdf_b) {
  const float a = pdf_a * pdf_a;
  const float b = pdf_b * pdf_b;
  return a + b > 0.0f ? a / (a + b) : 0.0f;
}


template <int N, typename RayHitN>
void intersect_n(RTCScene scene, const Ray* rays, Hit* hits, int count,
                 void (*intersect)(const int*, RTCScene, RTCIntersectContext*, RayHitN*)) {
  RayHitN packet;
  alignas(64) int valid[N];
  for (int i = 0; i < N; ++i) {
    const Ray& ray = rays[std::min(i, count - 1)];
    valid[i] = i < count ? -1 : 0;
    packet.ray.org_x[i] = ray.origin.x();
    packet.ray.org_y[i] = ray.origin.y();
    packet.ray.org_z[i] = ray.origin.z();
    packet.ray.dir_x[i] = ray.direction.x();
    packet.ray.dir_y[i] = ray.direction.y();
    packet.ray.dir_z[i] = ray.direction.z();
    packet.ray.tnear[i] = ray.t_near;
    packet.ray.tfar[i] = ray.t_far;
    packet.ray.time[i] = 0.0f;
    packet.ray.mask[i] = 0xFFFFFFFFu;
    packet.ray.id[i] = static_cast<unsigned>(i);
    packet.ray.flags[i] = 0;
    packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    packet.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  intersect(valid, scene, &context, &packet);
  for (int i = 0; i < count; ++i) {
    Hit& h = hits[i];
    if (packet.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) {
      h = Hit{};
      continue;
    }
    h.object = static_cast<int>(packet.hit.geomID[i]);
    h.primitive = static_cast<int>(packet.hit.primID[i]);
    h.u = packet.hit.u[i];
    h.v = packet.hit.v[i];
    h.t = packet.ray.tfar[i];
  }
}

}  // namespace

void fill_ray(RTCRay& r, const Ray& ray) {
  r.org_x = ray.origin.x();
  r.org_y = ray.origin.y();
  r.org_z = ray.origin.z();
  r.dir_x = ray.direction.x();
  r.dir_y = ray.direction.y();
  r.dir_z = ray.direction.z();
  r.tnear = ray.t_near;
  r.tfar = ray.t_far;
  r.time = 0.0f;
  r.mask = 0xFFFFFFFFu;
  r.id = 0;
  r.flags = 0;
}

Hit PathTracer::intersect(RTCScene scene, const Ray& ray) {
  RTCRayHit rayhit;
  fill_ray(rayhit.ray, ray);
  rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rayhit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcIntersect1(scene, &context, &rayhit);
  Hit hit;
  if (rayhit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return hit;
  hit.object = static_cast<int>(rayhit.hit.geomID);
  hit.primitive = static_cast<int>(rayhit.hit.primID);
  hit.u = rayhit.hit.u;
  hit.v = rayhit.hit.v;
  hit.t = rayhit.ray.tfar;
  return hit;
}

void PathTracer::intersect_packet(const Ray* rays, Hit* hits, int count, int packet_size) const {
  if (observer_) {
    for (int i = 0; i < count; ++i) observer_->traced(rays[i], RayKind::camera);
  }
  RTCScene scene = scene_.scene.get();
  switch (packet_size) {
    case 4:
      intersect_n<4, RTCRayHit4>(scene, rays, hits, count, rtcIntersect4);
      return;
    case 8:
      intersect_n<8, RTCRayHit8>(scene, rays, hits, count, rtcIntersect8);
      return;
    case 16:
      intersect_n<16, RTCRayHit16>(scene, rays, hits, count, rtcIntersect16);
      return;
    default:
      for (int i = 0; i < count; ++i) hits[i] = intersect(scene, rays[i]);
  }
}

bool PathTracer::occluded(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float t_far) const {
  const Ray shadow{origin, direction, 0.0f, t_far};
  if (observer_) observer_->traced(shadow, RayKind::shadow);
  RTCRay ray;
  fill_ray(ray, shadow);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcOccluded1(scene_.scene.get(), &context, &ray);
  // Embree marks an occluded ray by setting tfar to -inf.
  return ray.tfar < 0.0f;
}

Rgb PathTracer::radiance(const Ray& camera_ray, const Hit& first_hit, SampleStream& rng,
                         const EnvironmentLight::PendingSample& first_light) const {
  const EnvironmentLight& environment = *scene_.environment;
  Rgb radiance = Rgb::Zero();
  Rgb throughput = Rgb::Ones();
  Ray ray = camera_ray;
  Hit hit = first_hit;
  float previous_pdf = 0.0f;  // BSDF density of the last bounce; 0 for the camera ray
  // The environment sample of the current vertex and where the current ray would meet the
  // environment, both begun before the ray was traced (the first numbers a vertex draws are
  // its environment sample's, so drawing them early changes no number).
  EnvironmentLight::PendingSample light_start = first_light;
  EnvironmentLight::Lookup escape{};
  // `scatterings` counts the surface interactions on the light's way to the camera: 1 is direct
  // lighting (a light sampled from, or a BSDF-sampled ray reaching a light from, the first hit),
  // which is never clamped; more is indirect, as Cycles splits "Clamp Direct" and "Clamp Indirect".
  const bool rgb_sum = options_.clamp_measure == RenderOptions::ClampMeasure::rgb_sum;
  auto add = [&](const Rgb& contribution, int scatterings) {
    if (!contribution.allFinite()) return;
    if (scatterings > 1 && options_.max_indirect_luminance > 0.0f) {
      const float measure = rgb_sum ? contribution.abs().sum() : luminance(contribution);
      if (measure > options_.max_indirect_luminance) {
        radiance += contribution * (options_.max_indirect_luminance / measure);
        return;
      }
    }
    radiance += contribution;
  };

  for (int bounce = 0;; ++bounce) {
    if (hit.object < 0) {
      if (bounce == 0) {
        if (scene_.environment_visible) add(throughput * environment.background(ray.direction), bounce);
      } else {
        const auto light = environment.evaluate(escape);
        add(throughput * light.radiance * power_heuristic(previous_pdf, light.pdf), bounce);
      }
      break;
    }
    const PreparedObject& object = scene_.objects[hit.object];
    if (const Emitter* emitter = object.bsdf->emitter()) {
      const Eigen::Vector3f& front = object.face_normals[hit.primitive];
      const float cos_light = -ray.direction.dot(front);
      if (cos_light > 0.0f || emitter->two_sided) {
        float w = 1.0f;
        if (bounce > 0) {
          const AreaLight& light = scene_.lights[scene_.light_of_object[hit.object]];
          const float light_pdf = hit.t * hit.t / (std::abs(cos_light) * light.area);
          w = power_heuristic(previous_pdf, light_pdf);
        }
        add(throughput * emitter->radiance * w, bounce);
      }
      break;
    }
    if (bounce >= options_.max_bounces) break;

    const Interaction it = make_interaction(object, hit, ray.direction);
    const Eigen::Vector3f wo = it.to_local(-ray.direction);
    const Bsdf& bsdf = *object.bsdf;

    // The BSDF sample comes first, so that its ray's environment record loads while the shadow
    // rays are traced; its numbers still come after the area lights' (which `light_numbers`
    // replays), as the stream's order of draws is part of the image.
    SampleStream light_numbers = rng;
    rng.skip(SampleStream::kDrawsPerTriple * scene_.lights.size());
    const auto sample = bsdf.sample(it.properties, wo, rng.next3());
    Eigen::Vector3f direction = Eigen::Vector3f::Zero();
    bool continues = false;
    if (sample) {
      direction = it.to_world(sample->wi).normalized();
      // Below the geometric surface (or not a number): the path ends rather than leak light.
      continues = direction.dot(it.geometric_normal) > 0.0f;
    }
    if (continues) escape = environment.locate(direction);

    // Next-event estimation: the environment.
    if (const auto light = environment.sample(light_start)) {
      if (light->direction.dot(it.geometric_normal) > 0.0f) {
        const Eigen::Vector3f wi = it.to_local(light->direction);
        const Rgb f = bsdf.eval(it.properties, wo, wi);
        if (f.maxCoeff() > 0.0f && !occluded(it.spawn_point(light->direction), light->direction, 1e30f)) {
          const float w = power_heuristic(light->pdf, bsdf.pdf(it.properties, wo, wi));
          add(throughput * f * light->radiance * (w / light->pdf), bounce + 1);
        }
      }
    }
    // Next-event estimation: each area light.
    for (const AreaLight& light : scene_.lights) {
      const Eigen::Vector3f u = light_numbers.next3();
      const PreparedObject& emitter = scene_.objects[light.object];
      const auto pick = light.triangles.sample(u.x());
      const Eigen::Vector3i& tri = emitter.mesh->faces[pick.bin];
      const float su = std::sqrt(u.y());
      const Eigen::Vector3f q = (1.0f - su) * emitter.vertices[tri[0]] +
                                su * (1.0f - u.z()) * emitter.vertices[tri[1]] + su * u.z() * emitter.vertices[tri[2]];
      const Eigen::Vector3f origin = it.spawn_point(q - it.position);
      Eigen::Vector3f to_light = q - origin;
      const float distance = to_light.norm();
      if (!(distance > 0.0f)) continue;
      to_light /= distance;
      if (!(to_light.dot(it.geometric_normal) > 0.0f)) continue;
      float cos_light = -to_light.dot(emitter.face_normals[pick.bin]);
      if (cos_light <= 0.0f && !light.two_sided) continue;
      cos_light = std::abs(cos_light);
      if (cos_light < 1e-6f) continue;
      const Eigen::Vector3f wi = it.to_local(to_light);
      const Rgb f = bsdf.eval(it.properties, wo, wi);
      if (!(f.maxCoeff() > 0.0f)) continue;
      if (occluded(origin, to_light, distance * (1.0f - 1e-4f) - it.offset)) continue;
      const float light_pdf = distance * distance / (cos_light * light.area);
      const float w = power_heuristic(light_pdf, bsdf.pdf(it.properties, wo, wi));
      add(throughput * f * light.radiance * (w / light_pdf), bounce + 1);
    }

    if (!continues) break;
    throughput *= sample->weight;
    previous_pdf = sample->pdf;
    if (bounce + 1 >= options_.russian_roulette_from) {
      const float survive = std::min(0.95f, throughput.maxCoeff());
      if (!(rng.next() < survive)) break;
      throughput /= survive;
    }
    ray = Ray{it.spawn_point(direction), direction, 0.0f, 1e30f};
    // The next vertex samples the environment only below the bounce limit.
    if (bounce + 1 < options_.max_bounces) light_start = begin_light_sample(rng);
    hit = intersect(ray);
  }
  return radiance;
}

}  // namespace ttool::render
