#include "bench_sets.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"

namespace ttool::bench {

namespace fs = std::filesystem;

const std::vector<std::string>& bench_tools() {
  static const std::vector<std::string> tools = {"auger_drill_bit_20_235", "brad_point_drill_bit_20_150",
                                                 "self_feeding_bit_50_90", "spade_drill_bit_25_150",
                                                 "twist_drill_bit_32_165"};
  return tools;
}

std::string sequence_recipe_text(const SequenceSet& set) {
  std::string tools;
  for (const auto& id : bench_tools()) tools += (tools.empty() ? "" : ", ") + id;
  const std::string size = set.width ? fmt::format("  size: [{}, {}]\n", *set.width, *set.height) : "";
  const std::string data = set.real_data.string();
  // Vibration of ±1 mm / ±0.5° (× drilling_shake while drilling); up to 60 % of the
  // bit in the wood; the environment drifts and flickers and strip lights hang above (lighting
  // and background change as the tool moves).
  return fmt::format(
      "# Written by ttool_track_bench (tests/bench/track/): the tracker benchmark's sequences.\n"
      "format_version: 1\n"
      "kind: sequence\n"
      "name: track-bench\n"
      "seed: 7\n"
      "count: {count}\n"
      "tools: [{tools}]\n"
      "camera:\n"
      "  calibration: {data}/ttool/calibration_orange_A_1280_720_r.yml\n"
      "output:\n"
      "{size}"
      "  format: jpg\n"
      "  jpeg_quality: 95\n"
      "render:\n"
      "  samples_per_pixel: {spp}\n"
      "  max_bounces: 3\n"
      "lighting:\n"
      "  hdri_folder: {data}/hdri\n"
      "  procedural_probability: 0.25\n"
      "  intensity: [0.6, 1.5]\n"
      "  temperature_k: [3500, 7000]\n"
      "  rotation_deg: [0, 360]\n"
      "split:\n"
      "  validation_fraction: 0\n"
      "writers: {{bop: true, classify: false, coco: false}}\n"
      "sequence:\n"
      "  frames: {frames}\n"
      "  fps: 30\n"
      "  mount: {{chuck_mm: [0, 75, 25], axis_pitch_deg: 13, jitter_mm: 2, jitter_deg: 0.7}}\n"
      "  vibration_mm: 1\n"
      "  vibration_deg: 0.5\n"
      "  drilling_vibration_factor: {shake}\n"
      "  approach_mm: [500, 900]\n"
      "  penetration: [0.2, 0.6]\n"
      "  drilling_share: 0.4\n"
      "  drill_pitch_down_deg: [35, 70]\n"
      "  clutter_boxes: 6\n",
      fmt::arg("count", set.frames * static_cast<int>(bench_tools().size())), fmt::arg("tools", tools),
      fmt::arg("data", data), fmt::arg("size", size), fmt::arg("spp", set.samples_per_pixel),
      fmt::arg("frames", set.frames), fmt::arg("shake", set.drilling_shake));
}

std::string set_folder_name(const SequenceSet& set) {
  return fmt::format("seq_{}x{}_{}f_{}spp_shake{}", set.width.value_or(1280), set.height.value_or(720), set.frames,
                     set.samples_per_pixel, set.drilling_shake);
}

namespace {

void run(const std::string& command) {
  std::fprintf(stderr, "+ %s\n", command.c_str());
  if (std::system(command.c_str()) != 0) throw Error(fmt::format("`{}` failed; see its message above.", command));
}

std::string quoted(const fs::path& path) { return "'" + path.string() + "'"; }

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

fs::path ensure_library(const fs::path& cache, const fs::path& source_dir) {
  const fs::path library = cache / "lib";
  if (!fs::exists(library / "library.json")) {
    run(fmt::format("{} library add-toolset {} --library {} --no-tracker-model", quoted(TTOOL_EXE),
                    quoted(source_dir / "recipes/toolsets/ttool-paper.yaml"), quoted(library)));
  }
  return library;
}

fs::path ensure_rendered(const SequenceSet& set, int sequences, const fs::path& cache, const fs::path& library) {
  const fs::path folder = cache / set_folder_name(set);
  const fs::path recipe = folder / "recipe.yaml";
  const std::string text = sequence_recipe_text(set);
  if (fs::exists(recipe)) {
    if (read_text(recipe) != text)
      throw Error(fmt::format("{} was written for another set-up; delete {} (or pass another --cache) to render it again.",
                              recipe.string(), folder.string()));
  } else {
    fs::create_directories(folder);
    write_file_atomic(recipe, text);
  }
  const fs::path dataset = folder / "dataset";
  // Frames are complete when their record is; `ttool render --resume` renders only the others.
  bool complete = true;
  for (int scene = 0; scene < sequences && complete; ++scene)
    for (int image = 0; image < set.frames && complete; ++image)
      complete = fs::exists(dataset / fmt::format("records/{:06d}/{:06d}.json", scene, image));
  if (!complete) {
    run(fmt::format("{} render --recipe {} --library {} --out {} --count {} --resume", quoted(TTOOL_EXE), quoted(recipe),
                    quoted(library), quoted(dataset), sequences * set.frames));
  }
  return dataset;
}

}  // namespace ttool::bench
