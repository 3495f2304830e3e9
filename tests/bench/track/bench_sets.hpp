#pragma once
// The benchmark's rendered `sequence` sets: the recipe each set is rendered from, the tool library
// they show, and rendering them with the `ttool` executable into a cache (resumable, so a killed
// run or a background render carries on where it stopped).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ttool::bench {

// The catalogue tools the sequences show, one per sequence, in this order (TTool's evaluation has
// all five: eval_*.csv).
const std::vector<std::string>& bench_tools();

struct SequenceSet {
  int frames = 300;                  // per sequence
  std::optional<int> width, height;  // output size; none = the full 1280x720 sensor
  int samples_per_pixel = 1;
  // The shake while drilling, × the ±1 mm / ±0.5° of the approach: 1 is the set-up, 3
  // what the sequence recipe does by default (a drill biting into timber shakes harder).
  double drilling_shake = 1.0;
  std::filesystem::path real_data;   // holds ttool/calibration_orange_A_1280_720_r.yml and hdri/
};

// The recipe text (docs/formats/render-recipe.md) of a set: one sequence per bench tool.
std::string sequence_recipe_text(const SequenceSet& set);
// The set's folder name in the cache, e.g. seq_1280x720_300f_1spp_shake1.
std::string set_folder_name(const SequenceSet& set);

// Creates CACHE/lib with the catalogue toolset (ttool-paper) when it is missing.
std::filesystem::path ensure_library(const std::filesystem::path& cache, const std::filesystem::path& source_dir);

// Writes CACHE/<set>/recipe.yaml (refusing a different one already there) and renders the first
// `sequences` sequences into CACHE/<set>/dataset with `ttool render --resume`. Returns the dataset.
std::filesystem::path ensure_rendered(const SequenceSet& set, int sequences, const std::filesystem::path& cache,
                                      const std::filesystem::path& library);

}  // namespace ttool::bench
