#pragma once
// The per-frame record OUT/records/<scene_id:06d>/<image_id:06d>.json: everything the aggregate
// files need from one frame (docs/formats/dataset.md lists the fields). It is written last, so
// its presence means all of the frame's files are complete.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ttool::render::dataset {

inline constexpr const char* kRecordFormat = "ttool_dataset_frame";
inline constexpr int kRecordVersion = 1;

struct FrameRecord {
  int scene_id = 0;
  int image_id = 0;
  bool is_validation = false;
  int width = 0;
  int height = 0;
  nlohmann::json json;  // the whole record
};

// Checks the fields finalize() relies on; throws ttool::Error naming `path` and telling the user
// to delete the record so that the frame is written again.
FrameRecord parse_frame_record(const std::string& text, const std::filesystem::path& path);

// Every record under OUT/records, sorted by (scene_id, image_id).
std::vector<FrameRecord> read_frame_records(const std::filesystem::path& out_dir);

}  // namespace ttool::render::dataset
