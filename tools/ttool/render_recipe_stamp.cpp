#include "render_recipe_stamp.hpp"

#include <fmt/format.h>

#include <string>

#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"
#include "ttool/core/sha256.hpp"

namespace ttool::cli {

namespace {

std::filesystem::path stamp_path(const std::filesystem::path& out_dir) { return out_dir / "recipe.stamp"; }

}  // namespace

std::string recipe_stamp(const std::filesystem::path& recipe_file, std::uint64_t seed) {
  // The recipe's bytes, not its parsed values: any edit, a comment included, counts as another recipe.
  return fmt::format("recipe_sha256 {}\nseed {}\n", sha256_file_hex(recipe_file), seed);
}

void check_recipe_stamp(const std::filesystem::path& out_dir, const std::string& stamp) {
  const std::filesystem::path path = stamp_path(out_dir);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return;
  if (read_file(path) == stamp) return;
  throw Error(fmt::format("--resume: {} was rendered from another recipe or seed (its {} differs); render into a new "
                          "--out folder, or drop --resume to render every image again.",
                          out_dir.string(), path.filename().string()));
}

void write_recipe_stamp(const std::filesystem::path& out_dir, const std::string& stamp) {
  std::filesystem::create_directories(out_dir);
  write_file_atomic(stamp_path(out_dir), stamp);
}

}  // namespace ttool::cli
