// ttool_track_bench: the tracker benchmark of issue 7 (docs/benchmarks.md, "Tracker").
//
// Renders `sequence` sets (the TTool camera, five catalogue drill bits, vibration, drilling into
// a beam up to 60 % of the bit, changing light and background) with `ttool render` into a cache,
// starts the tracker from the ground truth of the first frame perturbed by 5 mm and 5°, tracks
// every frame on one thread and reports the paper's errors beside TTool's published figures.
//
//   ttool_track_bench            # 5 tools x 300 frames at 1280x720, the shake throughout
//   ttool_track_bench --drilling-shake 3   # the recipe's default: the shake tripled while drilling
//   ttool_track_bench --quick    # 2 tools x 60 frames at 640x360, a smoke run
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <map>
#include <random>
#include <sstream>

#include "bench_metrics.hpp"
#include "bench_sequence.hpp"
#include "bench_sets.hpp"
#include "tracker_setting.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"
#include "ttool/core/library.hpp"
#include "ttool/track/library_tracker_model.hpp"
#include "ttool/track/tracker.hpp"

namespace {

using namespace ttool;
namespace fs = std::filesystem;

struct SequenceResult {
  std::string tool_id;
  std::vector<bench::FrameError> errors;
  std::vector<double> wall_ms, cpu_ms, scores, visible, seen_share;
  std::vector<track::TrackStatus> statuses;
};

double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

// The user's rough pose: 5° about a random axis through the model's centre and 5 mm along a
// random direction away from the truth.
Pose perturbed(const Pose& truth, const Eigen::Vector3d& centre_model, double mm, double degrees, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
  const Eigen::Vector3d shift = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized() * mm;
  const Eigen::Vector3d centre = truth * centre_model;
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(degrees * M_PI / 180.0, axis).toRotationMatrix();
  Pose out = truth;
  out.linear() = turn * truth.linear();
  out.translation() = turn * (truth.translation() - centre) + centre + shift;
  return out;
}

track::ViewpointModel library_tracker_model(const ToolLibrary& library, const std::string& id) {
  if (!fs::exists(track::tracker_model_path(library, id))) {
    const auto start = std::chrono::steady_clock::now();
    auto model = track::prepare_tracker_model(library, id);
    std::fprintf(stderr, "prepared the tracker model of %s in %.1f s\n", id.c_str(),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    return model;
  }
  return track::load_tracker_model(library, id);
}

// One sequence's tracker, as a user would start it: the rough pose, and the tool's views
// prepared at the distance that rough pose puts the camera from the tool (what `ttool track`
// advises), unless `library_views` keeps the library's model as it is.
struct SequenceStart {
  track::ViewpointModel model;
  Pose pose;
};

SequenceStart sequence_start(const bench::Sequence& sequence, const ToolLibrary& library, unsigned seed, bool library_views) {
  SequenceStart start{library_tracker_model(library, sequence.tool_id), {}};
  std::mt19937 rng(seed * 1000u + static_cast<unsigned>(sequence.scene_id));
  start.pose = perturbed(sequence.frames.front().truth, start.model.centre_mm, 5.0, 5.0, rng);
  const double distance = start.model.view_distance_for((start.pose * start.model.centre_mm).norm());
  if (library_views || std::abs(distance - start.model.sphere_radius_mm) <= 0.1 * distance) return start;
  track::ViewpointModelOptions options;
  options.sphere_subdivisions = 0;
  while (track::geodesic_view_count(options.sphere_subdivisions) < static_cast<int>(start.model.views.size()))
    ++options.sphere_subdivisions;  // as many views as the library's model
  options.points_per_view = start.model.points_per_view;
  options.image_size = start.model.image_size;
  options.depth_offset_stride_mm = start.model.depth_offset_stride_mm;
  options.sphere_radius_mm = distance;
  const auto t0 = std::chrono::steady_clock::now();
  start.model = track::build_tracker_model(library, sequence.tool_id, options);
  std::fprintf(stderr, "built the views of %s at %.0f mm in %.1f s\n", sequence.tool_id.c_str(), distance,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return start;
}

SequenceResult track_sequence(const bench::Sequence& sequence, SequenceStart start, const ToolLibrary& library,
                              const Camera& camera, const track::TrackerConfig& config, bool restart_at_truth) {
  const ToolEntry entry = library.get(sequence.tool_id);
  const bench::ToolAxis axis{entry.qa.bbox_min.z(), entry.qa.bbox_max.z()};
  track::Tracker tracker(std::move(start.model), camera, start.pose, config);

  SequenceResult result;
  result.tool_id = sequence.tool_id;
  for (const auto& frame : sequence.frames) {
    const cv::Mat bgr = cv::imread(frame.rgb.string(), cv::IMREAD_COLOR);
    if (bgr.empty()) throw Error(fmt::format("{} cannot be read; render the set again.", frame.rgb.string()));
    const auto wall0 = std::chrono::steady_clock::now();
    const double cpu0 = thread_cpu_ms();
    if (restart_at_truth && &frame != &sequence.frames.front()) tracker.set_pose(frame.truth);
    const track::FrameResult r = tracker.process(bgr);
    result.cpu_ms.push_back(thread_cpu_ms() - cpu0);
    result.wall_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall0).count());
    result.errors.push_back(bench::frame_error(r.pose, frame.truth, axis));
    result.scores.push_back(r.score);
    result.visible.push_back(frame.visible_fraction);
    result.seen_share.push_back(r.visible_share);
    result.statuses.push_back(r.status);
  }
  return result;
}

struct Summary {
  double tip = 0, base = 0, axis = 0, success = 0, wall_median = 0, wall_p95 = 0, cpu_median = 0, cpu_p95 = 0;
  int frames = 0, counts[3] = {0, 0, 0};
};

// Which frames a summary covers, by the tool's visible share (ground truth, for scoring only).
enum class Phase { all, air, wood };
// Below this visible share the bit counts as in the wood (the stand-free sequences show the
// whole bit in the air, give or take the chuck's rim).
constexpr double kInTheWood = 0.97;

bool in_phase(double visible, Phase phase) {
  return phase == Phase::all || (phase == Phase::air) == (visible >= kInTheWood);
}

Summary summarise(const std::vector<const SequenceResult*>& results, Phase phase = Phase::all) {
  std::vector<double> tip, base, axis, wall, cpu;
  int ok = 0;
  Summary s;
  for (const auto* r : results) {
    for (std::size_t i = 0; i < r->errors.size(); ++i) {
      if (!in_phase(r->visible[i], phase)) continue;
      const auto& e = r->errors[i];
      tip.push_back(e.tip_mm);
      base.push_back(e.base_mm);
      axis.push_back(e.axis_deg);
      ok += bench::frame_succeeds(e);
      wall.push_back(r->wall_ms[i]);
      cpu.push_back(r->cpu_ms[i]);
      ++s.counts[static_cast<int>(r->statuses[i])];
    }
  }
  s.frames = static_cast<int>(tip.size());
  s.tip = bench::mean(tip);
  s.base = bench::mean(base);
  s.axis = bench::mean(axis);
  s.success = s.frames > 0 ? 100.0 * ok / s.frames : 0.0;
  s.wall_median = bench::quantile(wall, 0.5);
  s.wall_p95 = bench::quantile(wall, 0.95);
  s.cpu_median = bench::quantile(cpu, 0.5);
  s.cpu_p95 = bench::quantile(cpu, 0.95);
  return s;
}

std::string row(const std::string& name, const Summary& s, const bench::PublishedErrors* ttool) {
  const std::string published =
      ttool ? fmt::format("{:.2f} | {:.2f} | {:.2f}", ttool->tip_mm, ttool->base_mm, ttool->axis_deg) : "– | – | –";
  return fmt::format("| {} | {} | {:.2f} | {:.2f} | {:.2f} | {:.1f} % | {}/{}/{} | {:.1f} / {:.1f} | {:.1f} / {:.1f} | {} |", name,
                     s.frames, s.tip, s.base, s.axis, s.success, s.counts[0], s.counts[1], s.counts[2], s.wall_median,
                     s.wall_p95, s.cpu_median, s.cpu_p95, published);
}

fs::path default_real_data() {
  if (const char* env = std::getenv("TTOOL_REAL_DATA")) return env;
  return fs::path(TTOOL_SOURCE_DIR) / ".." / "shared" / "data";
}

int run(int argc, char** argv) {
  CLI::App app{"Tracker benchmark (issue 7): rendered sequences, one thread, TTool's figures beside ours"};
  bool quick = false;
  int sequences = 0, frames = 0, spp = 1;
  unsigned seed = 1;
  std::string size, cache = TTOOL_BENCH_CACHE, dataset, library_dir,
                    real_data = default_real_data().string();
  app.add_flag("--quick", quick, "2 tools x 60 frames at 640x360: a smoke run");
  app.add_option("--sequences", sequences, "Sequences (tools) to track, 1-5 (default 5, --quick 2)")->check(CLI::Range(1, 5));
  app.add_option("--frames", frames, "Frames per sequence (default 300, --quick 60)")->check(CLI::Range(2, 10000));
  app.add_option("--size", size, "Output size WxH (default the full 1280x720; --quick 640x360)");
  app.add_option("--spp", spp, "Samples per pixel of the render")->capture_default_str()->check(CLI::Range(1, 1024));
  double drilling_shake = 1.0;
  app.add_option("--drilling-shake", drilling_shake,
                 "The shake while drilling, x the +-1 mm / +-0.5 deg of the approach (1: the issue's set-up; 3: the recipe's "
                 "default)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  app.add_option("--seed", seed, "Seed of the initial-pose perturbations")->capture_default_str();
  app.add_option("--cache", cache, "Folder for the tool library and the rendered sets")->capture_default_str();
  app.add_option("--dataset", dataset, "Track an existing `ttool render` output of a sequence recipe instead");
  app.add_option("--library", library_dir, "The library the --dataset was rendered from (default CACHE/lib)");
  std::string per_frame;
  std::vector<std::string> settings;
  app.add_option("--set", settings, "Change a TrackerConfig field, NAME=VALUE (repeatable; segment_scales=6,4,2,1,1)");
  app.add_option("--per-frame", per_frame, "Also write every frame's errors, status, score and time to this CSV file");
  app.add_option("--real-data", real_data, "Real data folder (TTool's calibration, HDRIs, eval_results.csv)")->capture_default_str();
  int track_first = 0;
  app.add_option("--track-first", track_first,
                 "Track only the first N frames of each sequence (a lock-on study on a set rendered longer)")
      ->check(CLI::Range(1, 100000));
  bool restart_at_truth = false, library_views = false;
  app.add_flag("--library-views", library_views,
               "Track with the library's tracker models as they are, instead of views built at the distance of the rough "
               "start pose");
  app.add_flag("--restart-at-truth", restart_at_truth,
               "Diagnosis: every frame after the first starts from its ground truth, which measures the refiner's accuracy "
               "apart from following the motion. Each start is a pose given from outside: the mount is forgotten and the "
               "lock-on searches around it, so add --set acquisition_hypotheses=1 to refine from the truth alone");
  CLI11_PARSE(app, argc, argv);

  const fs::path real = fs::weakly_canonical(real_data);
  bench::SequenceSet set;
  set.frames = frames > 0 ? frames : quick ? 60 : 300;
  set.samples_per_pixel = spp;
  set.drilling_shake = drilling_shake;
  set.real_data = real;
  if (!size.empty() || quick) {
    int w = 640, h = 360;
    if (!size.empty() && (std::sscanf(size.c_str(), "%dx%d", &w, &h) != 2 || w < 64 || h < 36))
      throw Error(fmt::format("--size {} is not WxH; write e.g. --size 640x360.", size));
    if (w != 1280 || h != 720) {
      set.width = w;
      set.height = h;
    }
  }
  if (sequences == 0) sequences = quick ? 2 : 5;

  const auto ttool_results = bench::read_ttool_results(real / "ttool/eval_results.csv");
  fs::path data_dir;
  fs::path lib_dir = library_dir.empty() ? fs::path(cache) / "lib" : fs::path(library_dir);
  if (dataset.empty()) {
    lib_dir = library_dir.empty() ? bench::ensure_library(cache, TTOOL_SOURCE_DIR) : lib_dir;
    data_dir = bench::ensure_rendered(set, sequences, cache, lib_dir);
  } else {
    data_dir = dataset;
  }
  const ToolLibrary library = ToolLibrary::open(lib_dir);
  const Camera camera = bench::read_dataset_camera(data_dir);
  std::vector<int> scenes = bench::dataset_scenes(data_dir);
  if (static_cast<int>(scenes.size()) > sequences) scenes.resize(static_cast<std::size_t>(sequences));

  std::vector<bench::Sequence> sequences_read;
  for (const int scene : scenes) {
    sequences_read.push_back(bench::read_sequence(data_dir, scene));
    auto& frames_read = sequences_read.back().frames;
    if (track_first > 0 && static_cast<int>(frames_read.size()) > track_first) frames_read.resize(static_cast<std::size_t>(track_first));
  }
  // Tracker models are built (on all cores) before any timing starts.
  std::vector<SequenceStart> starts;
  for (const auto& sequence : sequences_read) starts.push_back(sequence_start(sequence, library, seed, library_views));

  track::TrackerConfig config;
  for (const auto& setting : settings) bench::apply_tracker_setting(config, setting, "--set");

  const std::string machine_before = bench::machine_description();
  std::vector<SequenceResult> results;
  {
    // The tracker's own work on one thread, as on the tool's onboard computer.
    const tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
    cv::setNumThreads(1);
    for (std::size_t k = 0; k < sequences_read.size(); ++k) {
      const bench::Sequence& sequence = sequences_read[k];
      std::fprintf(stderr, "tracking scene %d (%s, %zu frames)\n", sequence.scene_id, sequence.tool_id.c_str(),
                   sequence.frames.size());
      results.push_back(track_sequence(sequence, std::move(starts[k]), library, camera, config, restart_at_truth));
    }
  }

  std::printf("Tracker benchmark: %zu sequences of %s, %dx%d, %d spp, start 5 mm / 5 deg off the truth (seed %u)\n",
              results.size(), data_dir.string().c_str(), camera.width(), camera.height(), spp, seed);
  std::printf("machine: %s (at the start); load average %.2f at the end\n", machine_before.c_str(), bench::load_average());
  std::string changed;
  for (const auto& setting : settings) changed += " " + setting;
  std::printf("views: %s\n", library_views ? "the library's tracker models" : "built at the rough start pose's distance");
  if (restart_at_truth) std::printf("every frame after the first starts from its ground truth (--restart-at-truth)\n");
  std::printf("tracker configuration: %s\n\n", changed.empty() ? "the defaults" : ("defaults but" + changed).c_str());
  std::printf("| tool | frames | tip mm | base mm | axis ° | success (2 mm, 2°) | TRACK/FREEZE/RESET | wall ms median / p95 | "
              "CPU ms median / p95 | TTool tip mm | TTool base mm | TTool axis ° |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<const SequenceResult*> all;
  for (const auto& r : results) {
    all.push_back(&r);
    const auto published = ttool_results.find(r.tool_id);
    std::printf("%s\n", row(r.tool_id, summarise({&r}), published == ttool_results.end() ? nullptr : &published->second).c_str());
  }
  const Summary total = summarise(all);
  if (!per_frame.empty()) {
    std::string csv = "tool,frame,visible,tip_mm,base_mm,axis_deg,axial_mm,status,score,seen_share,wall_ms,cpu_ms\n";
    for (const auto& r : results)
      for (std::size_t i = 0; i < r.errors.size(); ++i)
        csv += fmt::format("{},{},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{},{:.4f},{:.3f},{:.3f},{:.3f}\n", r.tool_id, i, r.visible[i],
                           r.errors[i].tip_mm, r.errors[i].base_mm, r.errors[i].axis_deg, r.errors[i].axial_mm,
                           track::to_string(r.statuses[i]), r.scores[i], r.seen_share[i], r.wall_ms[i], r.cpu_ms[i]);
    write_file_atomic(per_frame, csv);
  }
  // TTool's headline over 162 operations with 9 tools (3.9 ± 1 mm, 1.19 ± 0.6°) is the mean
  // position error (tip and base together).
  std::printf("%s\n", row("**all**", total, nullptr).c_str());
  std::printf("%s\n", row(fmt::format("in the air (visible >= {:.2f})", kInTheWood), summarise(all, Phase::air), nullptr).c_str());
  std::printf("%s\n\n", row(fmt::format("in the wood (visible < {:.2f})", kInTheWood), summarise(all, Phase::wood), nullptr).c_str());
  std::printf("TTool (published, 162 operations, 9 tools): mean position error 3.9 +- 1 mm, axis 1.19 +- 0.6 deg; its refiner "
              "takes 34 ms a frame at 1280x720 here (docs field notes).\n");
  std::printf("goals: tip %.2f and base %.2f mm <= 1 mm: %s; axis %.2f deg <= 0.5: %s; success %.1f %% >= 98: %s; median CPU "
              "%.1f ms <= 5: %s\n",
              total.tip, total.base, total.tip <= 1.0 && total.base <= 1.0 ? "met" : "NOT met", total.axis,
              total.axis <= 0.5 ? "met" : "NOT met", total.success, total.success >= 98.0 ? "met" : "NOT met",
              total.cpu_median, total.cpu_median <= 5.0 ? "met" : "NOT met");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ttool_track_bench: %s\n", e.what());
    return 1;
  }
}
