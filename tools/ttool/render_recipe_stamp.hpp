#pragma once
// OUT/recipe.stamp: which recipe and seed a dataset folder was rendered from, so that `--resume`
// never finishes a folder with images of another recipe (docs/formats/dataset.md).
#include <cstdint>
#include <filesystem>
#include <string>

namespace ttool::cli {

// The stamp of `recipe_file` rendered with `seed`.
std::string recipe_stamp(const std::filesystem::path& recipe_file, std::uint64_t seed);

// For `--resume`: throws ttool::Error, naming the folder and the fix, when `out_dir` is stamped
// with another stamp. A folder without one (new, or rendered before stamps existed) passes.
void check_recipe_stamp(const std::filesystem::path& out_dir, const std::string& stamp);

// Writes the stamp into `out_dir` (atomically; the folder is created).
void write_recipe_stamp(const std::filesystem::path& out_dir, const std::string& stamp);

}  // namespace ttool::cli
