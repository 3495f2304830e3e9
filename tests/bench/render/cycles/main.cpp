// The render benchmark of issue 4: one scene rendered by our Embree path tracer and by Blender
// Cycles (CPU, headless) at several sample counts, each against its own high-sample reference;
// images/s, RMSE, the throughput ratio at equal RMSE, and our ray rate against Embree's raw rate
// on the same rays. Not a test: it prints figures for docs/benchmarks.md.
//
//   ttool library add-parametric twist_drill_bit_32_165 --toolset recipes/toolsets/ttool-paper.yaml --library /tmp/ttool_bench_library
//   ttool_render_vs_cycles [--quick] [--out DIR] [--hdri FILE] [--library DIR --tool ID | --mesh FILE] ...
#include <CLI/CLI.hpp>
#include <sys/resource.h>
#include <sys/utsname.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "bench_scene.hpp"
#include "dataset_backends.hpp"
#include "image_error.hpp"
#include "ray_rates.hpp"
#include "ttool/core/error.hpp"
#include "ttool/render/blender_export.hpp"
#include "ttool/render/image_output.hpp"
#include "ttool/render/render.hpp"

namespace tr = ttool::render;
namespace tb = ttool::bench;

namespace {

std::string command_output(const char* command) {
  std::string out;
  if (FILE* pipe = popen(command, "r")) {
    char buffer[512];
    while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
    pclose(pipe);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  }
  return "unknown";
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec + 1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

struct Measured {
  int spp = 0;
  double seconds = 0.0;      // wall time per image (best of the repeats)
  double cpu_seconds = 0.0;  // CPU time of the rendering process (all threads) per image
  double rmse = 0.0;
};

std::vector<float> image_rgb(const std::filesystem::path& exr, int width, int height) {
  const auto image = tr::load_image(exr);
  if (image->width != width || image->height != height) {
    throw ttool::Error(exr.string() + " is " + std::to_string(image->width) + "x" + std::to_string(image->height) +
                       ", not the " + std::to_string(width) + "x" + std::to_string(height) + " asked for; check the job.");
  }
  return image->rgb;
}

// Ours on the left, Cycles on the right, 8 px apart, filmic tone curve.
void write_side_by_side(const std::filesystem::path& path, const std::vector<float>& left,
                        const std::vector<float>& right, int width, int height) {
  const int gap = 8;
  tr::RenderOutput out;
  out.width = 2 * width + gap;
  out.height = height;
  out.rgb.assign(static_cast<std::size_t>(out.width) * height * 3, 1.0f);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      for (int c = 0; c < 3; ++c) {
        const std::size_t src = (static_cast<std::size_t>(y) * width + x) * 3 + c;
        out.rgb[(static_cast<std::size_t>(y) * out.width + x) * 3 + c] = left[src];
        out.rgb[(static_cast<std::size_t>(y) * out.width + x + width + gap) * 3 + c] = right[src];
      }
    }
  }
  tr::write_rgb_image(path, out, {}, 88);
}

std::filesystem::path default_hdri() {
  if (const char* env = std::getenv("TTOOL_REAL_DATA"); env && *env) {
    return std::filesystem::path(env) / "hdri/empty_warehouse_01_1k.hdr";
  }
  return std::filesystem::path(TTOOL_SOURCE_DIR) / "../shared/data/hdri/empty_warehouse_01_1k.hdr";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Render benchmark: ttool's Embree path tracer against Blender Cycles at equal RMSE."};
  bool quick = false;
  std::filesystem::path out_dir = "/tmp/ttool_render_vs_cycles";
  std::filesystem::path hdri = default_hdri();
  std::string tool_id = "twist_drill_bit_32_165";
  std::filesystem::path library = "/tmp/ttool_bench_library";
  std::filesystem::path mesh_file;
  std::vector<int> spp_list;
  int reference_spp = 0;
  int size = 384;
  int max_bounces = 8;
  float clamp = 10.0f;
  bool skip_blender = false;
  app.add_flag("--quick", quick, "192 x 192, sample counts 4, 16, 64 against 512-spp references (under 2 minutes on an idle machine)");
  app.add_option("--out", out_dir, "directory for the images, the Blender job and its log");
  app.add_option("--hdri", hdri, "equirectangular HDR environment")->check(CLI::ExistingFile);
  app.add_option("--tool", tool_id, "catalogue tool id, read from --library");
  app.add_option("--library", library, "tool library holding --tool (ttool library add-parametric)");
  app.add_option("--mesh", mesh_file, "use this mesh (mm, canonical frame; brush.txt beside it) instead")
      ->check(CLI::ExistingFile);
  app.add_option("--spp", spp_list, "sample counts to measure (default 4 16 64 256)");
  app.add_option("--reference-spp", reference_spp, "samples of each renderer's reference (default 4096)");
  app.add_option("--size", size, "image width and height in pixels")->check(CLI::Range(16, 4096));
  app.add_option("--bounces", max_bounces, "maximum path length, both renderers")->check(CLI::Range(1, 64));
  app.add_option("--clamp", clamp, "indirect clamp (sum of RGB, as Cycles), both renderers; 0 = off");
  app.add_flag("--skip-blender", skip_blender, "measure our renderer only");
  tb::DatasetBenchOptions dataset;
  app.add_option("--dataset-recipe", dataset.recipe,
                 "instead: both backends' dataset path (ttool render --backend) on this recipe's frames")
      ->check(CLI::ExistingFile);
  app.add_option("--dataset-library", dataset.library, "tool library of --dataset-recipe");
  app.add_option("--dataset-tool", dataset.tool, "render only this tool of the library");
  app.add_option("--dataset-count", dataset.count, "images of --dataset-recipe")->check(CLI::Range(1, 10000));
  app.add_option("--dataset-spp", dataset.spp, "samples per pixel of the measured run")->check(CLI::Range(1, 65536));
  app.add_option("--dataset-reference-spp", dataset.reference_spp, "samples per pixel of the references")
      ->check(CLI::Range(1, 65536));
  CLI11_PARSE(app, argc, argv);
  if (!dataset.recipe.empty()) {
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    dataset.size = app.count("--size") ? size : 192;
    dataset.out_dir = out_dir;
    return tb::run_dataset_backends(dataset);
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // progress shows as it happens, also into a file
  if (quick && app.count("--size") == 0) size = 192;
  if (spp_list.empty()) spp_list = quick ? std::vector<int>{4, 16, 64} : std::vector<int>{4, 16, 64, 256};
  if (reference_spp == 0) reference_spp = quick ? 512 : 4096;
  std::sort(spp_list.begin(), spp_list.end());

  try {
    const auto bench_start = std::chrono::steady_clock::now();
    std::filesystem::create_directories(out_dir);
    std::printf("== machine\n%s\nCPU: %s\nhardware threads: %u; load average at start: %s\n",
                command_output("uname -a").c_str(), cpu_model().c_str(), std::thread::hardware_concurrency(),
                load_average().c_str());

    const tb::BenchScene bench = tb::make_bench_scene(tool_id, library, mesh_file, hdri, size);
    tr::RenderOptions options;
    options.max_bounces = max_bounces;
    options.max_indirect_luminance = clamp;
    options.clamp_measure = tr::RenderOptions::ClampMeasure::rgb_sum;
    std::printf("\n== scene\n%s (brushed steel, roughness 0.3, anisotropic 0.7) on a Lambertian floor, %zu triangles; "
                "%s; pinhole %dx%d, f = %.0f px; max %d bounces, clamp indirect %.1f (sum of RGB), "
                "no denoising, box pixel filter\n",
                bench.tool_id.c_str(), bench.triangles, hdri.filename().string().c_str(), size, size,
                bench.camera.fx(), max_bounces, clamp);

    // ---- ours
    auto t0 = std::chrono::steady_clock::now();
    const tr::PreparedScene prepared(bench.scene);
    const double prepare_s = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    const tr::RayTable table(bench.camera);
    const double table_s = seconds_since(t0);
    auto render_ours = [&](int spp, std::uint64_t seed, int repeats, Measured& m) {
      tr::RenderOptions o = options;
      o.samples_per_pixel = spp;
      tr::RenderOutput out;
      m.spp = spp;
      m.seconds = 1e30;
      m.cpu_seconds = 1e30;
      for (int r = 0; r < repeats; ++r) {
        const double cpu0 = process_cpu_seconds();
        const auto start = std::chrono::steady_clock::now();
        out = tr::render_image(prepared, table, bench.world_from_camera, seed, o);
        m.seconds = std::min(m.seconds, seconds_since(start));
        m.cpu_seconds = std::min(m.cpu_seconds, process_cpu_seconds() - cpu0);
      }
      return out;
    };
    std::printf("rendering ours ...\n");
    Measured ours_ref;
    const tr::RenderOutput reference = render_ours(reference_spp, 1000, 1, ours_ref);
    tr::write_rgb_image(out_dir / "ours_reference.exr", reference);
    std::vector<Measured> ours;
    std::vector<std::vector<float>> ours_images;
    for (int spp : spp_list) {
      Measured m;
      const tr::RenderOutput out = render_ours(spp, 1, spp <= 64 ? 3 : 1, m);
      m.rmse = tb::rmse(out.rgb, reference.rgb);
      tr::write_rgb_image(out_dir / ("ours_" + std::to_string(spp) + ".exr"), out);
      ours.push_back(m);
      ours_images.push_back(out.rgb);
    }

    // ---- Cycles
    std::vector<Measured> cycles;
    Measured cycles_ref;
    tr::BlenderRunReport report;
    std::vector<float> cycles_reference;
    std::vector<std::vector<float>> cycles_images;
    if (!skip_blender) {
      tr::BlenderJob job;
      tr::BlenderSceneJob scene_job;
      scene_job.scene = bench.scene;
      scene_job.options = options;
      auto frame = [&](const std::string& name, int spp, std::uint64_t seed) {
        tr::BlenderFrame f;
        f.name = name;
        f.camera = bench.camera;
        f.world_from_camera = bench.world_from_camera;
        f.seed = seed;
        f.samples_per_pixel = spp;
        return f;
      };
      // A small first frame takes Cycles' one-off kernel and scene preparation out of the timings.
      scene_job.frames.push_back(frame("cycles_warmup", 1, 7));
      for (int spp : spp_list) scene_job.frames.push_back(frame("cycles_" + std::to_string(spp), spp, 1));
      scene_job.frames.push_back(frame("cycles_reference", reference_spp, 1000));
      job.scenes.push_back(scene_job);
      const auto job_json = tr::write_blender_job(job, out_dir / "blender_job");
      std::printf("rendering Cycles (%s) ...\n", tr::find_blender().string().c_str());
      report = tr::run_blender(job_json, out_dir / "cycles");
      cycles_reference = image_rgb(report.frames.back().image, size, size);
      cycles_ref.spp = reference_spp;
      cycles_ref.seconds = report.frames.back().render_seconds;
      cycles_ref.cpu_seconds = report.frames.back().render_cpu_seconds;
      for (std::size_t i = 0; i < spp_list.size(); ++i) {
        const auto& f = report.frames[i + 1];
        Measured m;
        m.spp = spp_list[i];
        m.seconds = f.render_seconds;
        m.cpu_seconds = f.render_cpu_seconds;
        cycles_images.push_back(image_rgb(f.image, size, size));
        m.rmse = tb::rmse(cycles_images.back(), cycles_reference);
        cycles.push_back(m);
      }
    }

    // ---- report
    const double ref_mean = tb::mean_value(reference.rgb);
    std::printf("\n== ours: scene prepared in %.3f s, ray table in %.3f s (once per scene / camera)\n", prepare_s,
                table_s);
    if (!skip_blender) {
      std::printf("== Cycles (Blender 3.4, CPU): process %.2f s; start-up until the first frame %.2f s (of which "
                  "scene build %.2f s); warm-up frame (1 spp, kernels and first BVH) %.2f s\n",
                  report.process_seconds, report.startup_seconds,
                  report.scene_build_seconds.empty() ? 0.0 : report.scene_build_seconds.front(),
                  report.frames.front().render_seconds);
    }
    std::printf("\nRMSE: linear RGB against the renderer's own %d-spp reference (mean pixel value %.4f). Wall time "
                "per image with 2 threads each; CPU-s = CPU time of the whole process during the image.\n",
                reference_spp, ref_mean);
    std::printf("| spp | ours s | ours CPU-s | ours images/s | ours RMSE | Cycles s | Cycles CPU-s | Cycles images/s | "
                "Cycles RMSE |\n|---|---|---|---|---|---|---|---|---|\n");
    for (std::size_t i = 0; i < ours.size(); ++i) {
      std::printf("| %d | %.3f | %.3f | %.2f | %.4f |", ours[i].spp, ours[i].seconds, ours[i].cpu_seconds,
                  1.0 / ours[i].seconds, ours[i].rmse);
      if (!skip_blender) {
        std::printf(" %.3f | %.3f | %.2f | %.4f |\n", cycles[i].seconds, cycles[i].cpu_seconds,
                    1.0 / cycles[i].seconds, cycles[i].rmse);
      } else {
        std::printf(" – | – | – | – |\n");
      }
    }
    std::printf("| %d (reference) | %.2f | %.2f | | | %.2f | %.2f | | |\n", reference_spp, ours_ref.seconds,
                ours_ref.cpu_seconds, cycles_ref.seconds, cycles_ref.cpu_seconds);

    if (!skip_blender) {
      std::vector<tb::ErrorPoint> cycles_wall, cycles_cpu;
      for (const auto& m : cycles) {
        cycles_wall.push_back({m.seconds, m.rmse});
        cycles_cpu.push_back({m.cpu_seconds, m.rmse});
      }
      std::printf("\nThroughput ratio at equal RMSE: Cycles' time per image at our RMSE (log-log interpolation "
                  "between its sample counts) over ours; Blender start-up excluded.\n");
      for (const auto& m : ours) {
        bool extrapolated_wall = false, extrapolated_cpu = false;
        const double tw = tb::seconds_at_rmse(cycles_wall, m.rmse, &extrapolated_wall);
        const double tc = tb::seconds_at_rmse(cycles_cpu, m.rmse, &extrapolated_cpu);
        std::printf("  ours %4d spp (RMSE %.4f): Cycles needs %.3f s / %.3f CPU-s -> %.1fx wall, %.1fx CPU%s\n", m.spp,
                    m.rmse, tw, tc, tw / m.seconds, tc / m.cpu_seconds,
                    extrapolated_wall || extrapolated_cpu ? " (extrapolated beyond Cycles' measured range)" : "");
      }
      const double consistency = tb::rmse(reference.rgb, cycles_reference);
      std::printf("\nConsistency: RMSE(ours reference, Cycles reference) = %.4f (%.1f%% of the mean pixel value); "
                  "means %.4f (ours) vs %.4f (Cycles)\n",
                  consistency, 100.0 * consistency / ref_mean, ref_mean, tb::mean_value(cycles_reference));
      for (std::size_t i = 0; i < spp_list.size(); ++i) {
        write_side_by_side(out_dir / ("side_by_side_" + std::to_string(spp_list[i]) + "spp.jpg"), ours_images[i],
                           cycles_images[i], size, size);
      }
      write_side_by_side(out_dir / "side_by_side_reference.jpg", reference.rgb, cycles_reference, size, size);
    }

    // ---- rays
    {
      tr::RenderOptions o = options;
      o.samples_per_pixel = quick ? 2 : 4;
      const tb::RayRates rates = tb::measure_ray_rates(prepared, table, bench.world_from_camera, o, 3, quick ? 1 : 2);
      std::printf("\nRay throughput, one thread, %d spp render: %zu rays (%zu camera, %zu extension, %zu shadow)\n",
                  o.samples_per_pixel, rates.rays, rates.camera_rays, rates.extension_rays, rates.shadow_rays);
      std::printf("  (CPU time, best of %d)\n  ours (whole render)                               %.2f Mrays/s\n",
                  quick ? 1 : 2, rates.ours() / 1e6);
      std::printf("  Embree rtcIntersect1/Occluded1 on the same rays   %.2f Mrays/s -> ours = %.0f%%\n",
                  rates.raw_single() / 1e6, 100.0 * rates.ours() / rates.raw_single());
      std::printf("  Embree rtcIntersect16/Occluded16 on the same rays %.2f Mrays/s -> ours = %.0f%%\n",
                  rates.raw_packet() / 1e6, 100.0 * rates.ours() / rates.raw_packet());
    }
    std::printf("\nbenchmark wall time %.1f s; load average at end: %s; images in %s\n", seconds_since(bench_start),
                load_average().c_str(), out_dir.string().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ttool_render_vs_cycles: %s\n", e.what());
    return 1;
  }
}
