// Measures the renderer on a representative scene: a brushed-steel twist bit over a timber beam,
// lit by an HDRI, seen through the TTool camera. Prints rays/s for single-ray and packet Embree
// calls, sub-pixel ray costs and image render times, and writes the pictures.
//
//   ttool_render_bench <calibration.yml> <environment.hdr> <output-dir> [samples-per-pixel] [--render-only | --environment-only]
// --render-only renders the 384 × 384 image once (for profilers); --environment-only times the
// environment light's sample() and evaluate() alone.
#include <sys/resource.h>
#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "path_tracer.hpp"
#include "ttool/core/camera_io.hpp"
#include "ttool/core/error.hpp"
#include "ttool/render/image_output.hpp"
#include "ttool/render/environment.hpp"
#include "ttool/render/image.hpp"
#include "ttool/render/microfacet.hpp"
#include "ttool/render/render.hpp"
#include "ttool/render/shapes.hpp"

namespace tr = ttool::render;

namespace {

double seconds_of(const std::function<void()>& work) {
  const auto start = std::chrono::steady_clock::now();
  work();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// CPU seconds of the whole process (all threads): the machine may be shared, so wall time
// alone overstates the cost.
double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec + 1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

struct Timing {
  double wall;
  double cpu;
};

Timing timing_of(const std::function<void()>& work) {
  const double cpu0 = process_cpu_seconds();
  const double wall = seconds_of(work);
  return {wall, process_cpu_seconds() - cpu0};
}

// A twist drill: round shank, two helical flutes, 118° point; brush along +z. Canonical frame.
ttool::TriangleMesh make_twist_bit(double radius, double shank_length, double flute_length) {
  const int around = 128;
  const double tip_length = radius / std::tan(59.0 * M_PI / 180.0);
  const double total = shank_length + flute_length + tip_length;
  const int rows = 320;
  const double pitch = 9.0 * radius;
  ttool::TriangleMesh mesh;
  auto radius_at = [&](double theta, double z) {
    if (z <= shank_length) return radius;
    const double helix = theta - 2.0 * M_PI * (z - shank_length) / pitch;
    const double ease = std::min(1.0, (z - shank_length) / (0.6 * radius));
    const double flute = std::pow(std::max(0.0, std::cos(2.0 * helix)), 2.0);
    double r = radius * (1.0 - 0.42 * ease * flute);
    if (z > shank_length + flute_length) r *= std::max(0.0, 1.0 - (z - shank_length - flute_length) / tip_length);
    return r;
  };
  for (int j = 0; j <= rows; ++j) {
    const double z = total * j / rows;
    for (int i = 0; i < around; ++i) {
      const double theta = 2.0 * M_PI * i / around;
      const double r = radius_at(theta, z);
      mesh.vertices.emplace_back(r * std::cos(theta), r * std::sin(theta), z);
    }
  }
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < around; ++i) {
      const int a = j * around + i;
      const int b = j * around + (i + 1) % around;
      mesh.faces.emplace_back(a, b, b + around);
      mesh.faces.emplace_back(a, b + around, a + around);
    }
  }
  const int centre = static_cast<int>(mesh.vertices.size());
  mesh.vertices.emplace_back(0.0, 0.0, 0.0);
  for (int i = 0; i < around; ++i) mesh.faces.emplace_back(centre, (i + 1) % around, i);
  mesh.brush.assign(mesh.vertices.size(), Eigen::Vector3f::UnitZ());
  return mesh;
}

// The TTool view: the camera frame is the world; the bit comes up from below the camera.
tr::Scene make_scene(const std::filesystem::path& hdri, double tilt_deg, bool with_surroundings) {
  tr::Scene scene;
  scene.environment.map = hdri;
  const double t = tilt_deg * M_PI / 180.0;
  const Eigen::Vector3d up(0.0, -std::cos(t), -std::sin(t));
  scene.environment.world_from_env = tr::orient_environment(up, Eigen::Vector3d::UnitZ(), 140.0);

  tr::SceneObject bit;
  bit.mesh = std::make_shared<const ttool::TriangleMesh>(make_twist_bit(5.0, 40.0, 110.0));
  const Eigen::Vector3d chuck(4.0, 62.0, -20.0);
  const Eigen::Vector3d tip_target(0.0, 12.0, 170.0);
  const Eigen::Vector3d axis = (tip_target - chuck).normalized();
  bit.world_from_model = Eigen::Translation3d(chuck) *
                         Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis) *
                         Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ());
  bit.material = tr::Conductor::steel(0.28f, 0.75f);
  bit.instance_id = 1;
  bit.normals = tr::ShadingNormals::smooth;
  bit.crease_angle_deg = 60.0f;
  scene.objects.push_back(bit);
  if (!with_surroundings) return scene;

  // A timber beam across the view below the bit, on a floor. "Level" coordinates (y down,
  // z forward, horizontal) turn into camera coordinates by the camera's tilt.
  const Eigen::Isometry3d camera_from_level(Eigen::AngleAxisd(t, Eigen::Vector3d::UnitX()));
  tr::SceneObject beam;
  beam.mesh = std::make_shared<const ttool::TriangleMesh>(tr::make_box(Eigen::Vector3d(1200.0, 160.0, 240.0)));
  beam.world_from_model = camera_from_level * Eigen::Translation3d(Eigen::Vector3d(-80.0, 330.0, 520.0)) *
                          Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY());
  tr::Diffuse wood;
  wood.wood = tr::WoodGrain{};
  wood.wood->pith_point_mm = Eigen::Vector3d(0.0, 260.0, -150.0);
  wood.wood->ring_spacing_mm = 5.0f;
  wood.roughness = 0.55f;
  wood.specular = 0.4f;
  beam.material = wood;
  scene.objects.push_back(beam);

  tr::SceneObject floor;
  floor.mesh = std::make_shared<const ttool::TriangleMesh>(
      tr::make_quad({-4000.0, 0.0, -4000.0}, {0.0, 0.0, 8000.0}, {8000.0, 0.0, 0.0}));
  floor.world_from_model = camera_from_level * Eigen::Translation3d(0.0, 410.0, 0.0);
  tr::Diffuse concrete;
  concrete.albedo = tr::Rgb(0.30f, 0.29f, 0.27f);
  concrete.roughness = 0.8f;
  floor.material = concrete;
  scene.objects.push_back(floor);
  return scene;
}

struct RayBatch {
  std::vector<tr::Ray> rays;
};

// Camera rays, 4 jittered per pixel, in scanline order (coherent), and diffuse bounce rays from
// their hit points (incoherent).
void make_rays(const tr::PreparedScene& scene, const tr::RayTable& table, RayBatch& primary, RayBatch& secondary) {
  const tr::PathTracer tracer(scene.impl(), tr::RenderOptions{});
  for (int y = 0; y < table.height(); ++y) {
    for (int x = 0; x < table.width(); ++x) {
      if (!table.valid(x, y)) continue;
      const std::uint64_t pixel = static_cast<std::uint64_t>(y) * table.width() + x;
      for (int s = 0; s < 4; ++s) {
        const auto d = table.ray(x, y, tr::pixel_jitter(1, pixel, s));
        if (d) primary.rays.push_back({Eigen::Vector3f::Zero(), *d, 0.0f, 1e30f});
      }
    }
  }
  for (std::size_t i = 0; i < primary.rays.size(); ++i) {
    const tr::Hit hit = tracer.intersect(primary.rays[i]);
    if (hit.object < 0) continue;
    const Eigen::Vector3f p = primary.rays[i].origin + hit.t * primary.rays[i].direction;
    tr::SampleStream rng(2, i, 0);
    Eigen::Vector3f d = tr::sample_cosine_hemisphere(rng.next(), rng.next());
    const Eigen::Vector3f n = -primary.rays[i].direction;
    const Eigen::Vector3f a = n.unitOrthogonal();
    const Eigen::Vector3f b = n.cross(a);
    d = (d.x() * a + d.y() * b + d.z() * n).normalized();
    secondary.rays.push_back({p + 0.01f * n, d, 0.0f, 1e30f});
  }
}

double rays_per_second(const tr::PathTracer& tracer, const RayBatch& batch, int packet) {
  std::vector<tr::Hit> hits(batch.rays.size());
  const double s = timing_of([&] {
                     const int n = static_cast<int>(batch.rays.size());
                     for (int i = 0; i < n; i += packet) {
                       const int count = std::min(packet, n - i);
                       if (packet == 1) {
                         hits[i] = tracer.intersect(batch.rays[i]);
                       } else {
                         tracer.intersect_packet(&batch.rays[i], &hits[i], count, packet);
                       }
                     }
                   }).cpu;
  return batch.rays.size() / s;
}

// One thread, CPU time per call, random numbers (so the lookups land anywhere in the map, as
// light samples from many surface points do): sample(u), evaluate(direction) of directions
// drawn uniformly on the sphere, and sample() when begin_sample() was called some work earlier
// (here: the previous iteration's evaluate), as the path tracer does before tracing a ray.
void time_environment(const std::filesystem::path& hdri) {
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const tr::EnvironmentLight env(tr::load_image(hdri), Eigen::Matrix3f::Identity(), 1.0f);
  const int n = 2000000;
  std::vector<Eigen::Vector2f> numbers(n);
  std::vector<Eigen::Vector3f> directions(n);
  tr::SampleStream rng(11, 0, 0);
  for (int i = 0; i < n; ++i) {
    numbers[i] = rng.next2();
    const float z = 2.0f * rng.next() - 1.0f;
    const float phi = 2.0f * tr::kPi * rng.next();
    const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    directions[i] = Eigen::Vector3f(r * std::cos(phi), r * std::sin(phi), z);
  }
  volatile float sink = 0.0f;
  for (int repeat = 0; repeat < 2; ++repeat) {
    const double sample_s = timing_of([&] {
                              float sum = 0.0f;
                              for (int i = 0; i < n; ++i) {
                                if (const auto s = env.sample(numbers[i])) sum += s->pdf;
                              }
                              sink = sink + sum;
                            }).cpu;
    const double evaluate_s = timing_of([&] {
                                float sum = 0.0f;
                                for (int i = 0; i < n; ++i) sum += env.evaluate(directions[i]).pdf;
                                sink = sink + sum;
                              }).cpu;
    const double overlapped_s = timing_of([&] {
                                  float sum = 0.0f;
                                  auto pending = env.begin_sample(numbers[0]);
                                  for (int i = 0; i < n; ++i) {
                                    const auto next = env.begin_sample(numbers[(i + 1) % n]);
                                    sum += env.evaluate(directions[i]).pdf;
                                    if (const auto s = env.sample(pending)) sum += s->pdf;
                                    pending = next;
                                  }
                                  sink = sink + sum;
                                }).cpu;
    std::printf("environment %s (%dx%d), 1 thread: sample %.1f ns, evaluate %.1f ns, evaluate + sample begun one "
                "evaluate earlier %.1f ns\n",
                hdri.filename().string().c_str(), env.image().width, env.image().height, 1e9 * sample_s / n,
                1e9 * evaluate_s / n, 1e9 * overlapped_s / n);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: ttool_render_bench <calibration.yml> <environment.hdr> <output-dir> [samples-per-pixel]\n";
    return 2;
  }
  try {
    const ttool::Camera camera = ttool::read_opencv_camera_yaml(argv[1]);
    const std::filesystem::path hdri = argv[2];
    const std::filesystem::path out_dir = argv[3];
    const int spp = argc > 4 ? std::stoi(argv[4]) : 64;
    std::filesystem::create_directories(out_dir);
    const tr::Scene scene = make_scene(hdri, 25.0, true);

    tr::PreparedScene* prepared_ptr = nullptr;
    const double prepare_s = seconds_of([&] { prepared_ptr = new tr::PreparedScene(scene); });
    std::unique_ptr<tr::PreparedScene> prepared(prepared_ptr);
    tr::RayTable* table_ptr = nullptr;
    const double table_s = seconds_of([&] { table_ptr = new tr::RayTable(camera); });
    std::unique_ptr<tr::RayTable> table(table_ptr);
    if (argc > 5 && std::string(argv[5]) == "--environment-only") {
      time_environment(hdri);
      return 0;
    }
    if (argc > 5 && std::string(argv[5]) == "--render-only") {
      const ttool::Camera square = camera.cropped(280, 0, 720, 720).scaled(384.0 / 720.0);
      tr::RenderOptions options;
      options.samples_per_pixel = spp;
      const Timing t = timing_of([&] {
        tr::write_rgb_image(out_dir / "bit_384.png", tr::render_image(*prepared, tr::RayTable(square), 7, options));
      });
      std::printf("render 384x384 @ %d spp: %.2f s wall, %.2f CPU-s\n", spp, t.wall, t.cpu);
      return 0;
    }
    std::size_t triangles = 0;
    for (const auto& o : scene.objects) triangles += o.mesh->faces.size();
    std::printf("scene: %zu triangles, prepared in %.3f s; ray table %dx%d in %.3f s\n", triangles, prepare_s,
                camera.width(), camera.height(), table_s);

    {
      // Ray throughput on one thread, so packet and single calls compare like for like.
      tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
      RayBatch primary;
      RayBatch secondary;
      make_rays(*prepared, *table, primary, secondary);
      const tr::PathTracer tracer(prepared->impl(), tr::RenderOptions{});
      // Best of three, interleaved, because the machine may be shared.
      double best_primary[17] = {};
      double best_secondary[17] = {};
      for (int repeat = 0; repeat < 3; ++repeat) {
        for (int packet : {1, 4, 8, 16}) {
          best_primary[packet] = std::max(best_primary[packet], rays_per_second(tracer, primary, packet));
          best_secondary[packet] = std::max(best_secondary[packet], rays_per_second(tracer, secondary, packet));
        }
      }
      for (int packet : {1, 4, 8, 16}) {
        std::printf("1 thread, packet %2d: primary %.2f Mrays/s, secondary %.2f Mrays/s (%zu rays each kind)\n", packet,
                    best_primary[packet] / 1e6, best_secondary[packet] / 1e6, primary.rays.size());
      }
      // Sub-pixel rays: the first-order table model vs the exact inverse camera model.
      volatile float sink = 0.0f;
      const int n = 2000000;
      const double table_time = seconds_of([&] {
        for (int i = 0; i < n; ++i) {
          const int x = (i * 7) % camera.width();
          const int y = (i * 13) % camera.height();
          const auto r = table->ray(x, y, tr::pixel_jitter(3, static_cast<std::uint64_t>(i), 0));
          if (r) sink = sink + r->x();
        }
      });
      const double exact_time = seconds_of([&] {
        for (int i = 0; i < n; ++i) {
          const int x = (i * 7) % camera.width();
          const int y = (i * 13) % camera.height();
          const auto offset = tr::pixel_jitter(3, static_cast<std::uint64_t>(i), 0);
          const auto r = camera.unproject(Eigen::Vector2d(x + offset.x(), y + offset.y()));
          if (r) sink = sink + static_cast<float>(r->x());
        }
      });
      std::printf("sub-pixel ray: table %.1f ns, exact unproject %.1f ns\n", 1e9 * table_time / n,
                  1e9 * exact_time / n);
    }

    const ttool::Camera square = camera.cropped(280, 0, 720, 720).scaled(384.0 / 720.0);
    const tr::RayTable square_table(square);
    auto render = [&](const tr::RayTable& rays, int samples, int packet, const char* label) {
      tr::RenderOptions options;
      options.samples_per_pixel = samples;
      options.primary_packet_size = packet;
      tr::RenderOutput out;
      const Timing t = timing_of([&] { out = tr::render_image(*prepared, rays, 7, options); });
      std::printf("render %s @ %d spp, primary packet %2d: %.2f s wall, %.2f CPU-s (2 threads)\n", label, samples,
                  packet, t.wall, t.cpu);
      return std::make_pair(out, t);
    };
    for (int repeat = 0; repeat < 2; ++repeat) {
      for (int packet : {1, 16}) render(square_table, spp, packet, "384x384");
    }
    {
      // The bit alone in front of the HDRI: the kind of simple scene the Cycles figure is for.
      const tr::PreparedScene bit_only(make_scene(hdri, 25.0, false));
      tr::RenderOptions options;
      options.samples_per_pixel = spp;
      tr::RenderOutput out;
      const Timing t = timing_of([&] { out = tr::render_image(bit_only, square_table, 7, options); });
      std::printf("render 384x384 @ %d spp, bit alone on the HDRI: %.2f s wall, %.2f CPU-s (2 threads)\n", spp, t.wall,
                  t.cpu);
      tr::write_rgb_image(out_dir / "bit_alone_384.png", out);
    }
    const tr::RenderOutput small = render(square_table, spp, tr::RenderOptions{}.primary_packet_size, "384x384").first;
    tr::write_rgb_image(out_dir / "bit_384.png", small);
    tr::write_instance_mask_png(out_dir / "bit_384_mask.png", small);
    const tr::RenderOutput full = render(*table, spp, tr::RenderOptions{}.primary_packet_size, "1280x720").first;
    tr::write_rgb_image(out_dir / "bit_1280.png", full);
    tr::write_rgb_image(out_dir / "bit_1280.jpg", full, {}, 90);
    tr::write_rgb_image(out_dir / "bit_1280.exr", full);
    tr::write_depth_png(out_dir / "bit_1280_depth.png", full);
    tr::write_instance_mask_png(out_dir / "bit_1280_mask.png", full);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "ttool_render_bench: " << e.what() << "\n";
    return 1;
  }
}
