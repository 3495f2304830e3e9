#pragma once
// Where every dataset file lives, relative to OUT (docs/formats/dataset.md). One place, so the
// writer, finalize() and the clean-up of stale temporaries agree on the names.
#include <filesystem>
#include <optional>
#include <string>
#include <utility>

#include "ttool/render/dataset_frame.hpp"

namespace ttool::render::dataset {

// BOP numbers file and folder names with 6 digits, so ids must lie in [0, 999999].
inline constexpr int kMaxId = 999999;

std::string id6(int id);

std::filesystem::path bop_split_dir(const DatasetInfo& info, bool is_validation);  // bop/<split>
std::filesystem::path bop_scene_dir(const DatasetInfo& info, bool is_validation, int scene_id);
std::filesystem::path bop_rgb_file(const DatasetInfo& info, bool is_validation, int scene_id, int image_id);
std::filesystem::path bop_depth_file(const DatasetInfo& info, bool is_validation, int scene_id, int image_id);
// folder is "mask" or "mask_visib"; files are <im_id:06d>_<gt_idx:06d>.png as in bop_toolkit.
std::filesystem::path bop_mask_file(const DatasetInfo& info, const char* folder, bool is_validation, int scene_id,
                                    int image_id, int gt_index);
std::filesystem::path classify_file(const DatasetInfo& info, bool is_validation, const std::string& tool_id,
                                    int scene_id, int image_id);
std::filesystem::path record_file(int scene_id, int image_id);     // records/<scene>/<image>.json
std::filesystem::path thumbnail_file(int scene_id, int image_id);  // records/<scene>/<image>.thumb.png

inline constexpr const char* kRecordsDir = "records";
inline constexpr const char* kLockFile = ".lock";
inline constexpr const char* kMosaicFile = "mosaic.jpg";

// The (scene_id, image_id) a per-frame file belongs to, from its path relative to OUT; nullopt
// for aggregate files (scene_gt.json, COCO, models, mosaic) and anything unknown.
std::optional<std::pair<int, int>> frame_of_file(const std::filesystem::path& relative);

}  // namespace ttool::render::dataset
