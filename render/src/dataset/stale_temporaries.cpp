#include "stale_temporaries.hpp"

#include <set>

#include "dataset_layout.hpp"

namespace ttool::render::dataset {
namespace fs = std::filesystem;

std::size_t remove_stale_temporaries(const fs::path& out_dir, const std::vector<FrameRecord>& records) {
  std::set<std::pair<int, int>> complete;
  for (const FrameRecord& r : records) complete.emplace(r.scene_id, r.image_id);
  std::vector<fs::path> stale;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(out_dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const std::size_t tmp = name.rfind(".tmp-");
    if (name.size() < 2 || name.front() != '.' || tmp == std::string::npos || tmp < 2) continue;
    if (!it->is_regular_file()) continue;
    const fs::path target = it->path().parent_path() / name.substr(1, tmp - 1);
    const auto frame = frame_of_file(target.lexically_relative(out_dir));
    if (!frame || complete.count(*frame)) stale.push_back(it->path());
  }
  std::size_t removed = 0;
  for (const fs::path& path : stale) removed += fs::remove(path, ec) ? 1 : 0;
  return removed;
}

}  // namespace ttool::render::dataset
