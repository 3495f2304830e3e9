#include "dataset_layout.hpp"

#include <fmt/format.h>

#include <cctype>
#include <vector>

namespace ttool::render::dataset {
namespace fs = std::filesystem;

namespace {

// The leading run of exactly 6 digits of `text` at `pos`, or -1.
int six_digits_at(const std::string& text, std::size_t pos) {
  if (text.size() < pos + 6) return -1;
  int value = 0;
  for (std::size_t i = pos; i < pos + 6; ++i) {
    if (!std::isdigit(static_cast<unsigned char>(text[i]))) return -1;
    value = value * 10 + (text[i] - '0');
  }
  if (text.size() > pos + 6 && std::isdigit(static_cast<unsigned char>(text[pos + 6]))) return -1;
  return value;
}

}  // namespace

std::string id6(int id) { return fmt::format("{:06d}", id); }

fs::path bop_split_dir(const DatasetInfo& info, bool is_validation) {
  return fs::path("bop") / (is_validation ? info.bop_val_split : info.bop_train_split);
}

fs::path bop_scene_dir(const DatasetInfo& info, bool is_validation, int scene_id) {
  return bop_split_dir(info, is_validation) / id6(scene_id);
}

fs::path bop_rgb_file(const DatasetInfo& info, bool is_validation, int scene_id, int image_id) {
  return bop_scene_dir(info, is_validation, scene_id) / "rgb" / (id6(image_id) + info.rgb_extension);
}

fs::path bop_depth_file(const DatasetInfo& info, bool is_validation, int scene_id, int image_id) {
  return bop_scene_dir(info, is_validation, scene_id) / "depth" / (id6(image_id) + ".png");
}

fs::path bop_mask_file(const DatasetInfo& info, const char* folder, bool is_validation, int scene_id, int image_id,
                       int gt_index) {
  return bop_scene_dir(info, is_validation, scene_id) / folder / (id6(image_id) + "_" + id6(gt_index) + ".png");
}

fs::path classify_file(const DatasetInfo& info, bool is_validation, const std::string& tool_id, int scene_id,
                       int image_id) {
  return fs::path("classify") / (is_validation ? "val" : "train") / tool_id /
         (id6(scene_id) + "_" + id6(image_id) + info.rgb_extension);
}

fs::path record_file(int scene_id, int image_id) { return fs::path(kRecordsDir) / id6(scene_id) / (id6(image_id) + ".json"); }

fs::path thumbnail_file(int scene_id, int image_id) {
  return fs::path(kRecordsDir) / id6(scene_id) / (id6(image_id) + ".thumb.png");
}

std::optional<std::pair<int, int>> frame_of_file(const fs::path& relative) {
  std::vector<std::string> parts;
  for (const auto& part : relative) parts.push_back(part.string());
  if (parts.size() < 2) return std::nullopt;
  const std::string& name = parts.back();
  const std::string& folder = parts[parts.size() - 2];
  if (parts.size() == 3 && parts[0] == kRecordsDir) {
    const int scene = six_digits_at(folder, 0);
    const int image = six_digits_at(name, 0);
    if (scene >= 0 && image >= 0) return std::make_pair(scene, image);
    return std::nullopt;
  }
  if (parts[0] == "classify" && parts.size() == 4) {
    const int scene = six_digits_at(name, 0);
    const int image = name.size() > 7 && name[6] == '_' ? six_digits_at(name, 7) : -1;
    if (scene >= 0 && image >= 0) return std::make_pair(scene, image);
    return std::nullopt;
  }
  if (parts[0] == "bop" && parts.size() == 5 &&
      (folder == "rgb" || folder == "depth" || folder == "mask" || folder == "mask_visib")) {
    const int scene = six_digits_at(parts[2], 0);
    const int image = six_digits_at(name, 0);
    if (scene >= 0 && image >= 0) return std::make_pair(scene, image);
  }
  return std::nullopt;
}

}  // namespace ttool::render::dataset
