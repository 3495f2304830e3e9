#include "frame_record.hpp"

#include <algorithm>

#include "dataset_layout.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"

namespace ttool::render::dataset {
namespace fs = std::filesystem;

FrameRecord parse_frame_record(const std::string& text, const fs::path& path) {
  const auto fail = [&](const std::string& why) {
    return Error("the frame record " + path.string() + " " + why + "; delete it so that the frame is written again.");
  };
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    throw fail("is not valid JSON");
  }
  if (!j.is_object() || j.value("format", "") != kRecordFormat || j.value("version", 0) != kRecordVersion) {
    throw fail(std::string("is not a ") + kRecordFormat + " record of version " + std::to_string(kRecordVersion));
  }
  for (const char* key : {"scene_id", "image_id", "width", "height"}) {
    if (!j.contains(key) || !j[key].is_number_integer()) throw fail(std::string("has no integer \"") + key + "\"");
  }
  for (const char* key : {"scene_camera", "scene_gt", "scene_gt_info", "coco_annotations", "thumbnail_file"}) {
    if (!j.contains(key)) throw fail(std::string("has no \"") + key + "\"");
  }
  if (!j.contains("is_validation") || !j["is_validation"].is_boolean()) throw fail("has no boolean \"is_validation\"");
  FrameRecord record;
  record.scene_id = j["scene_id"].get<int>();
  record.image_id = j["image_id"].get<int>();
  record.is_validation = j["is_validation"].get<bool>();
  record.width = j["width"].get<int>();
  record.height = j["height"].get<int>();
  record.json = std::move(j);
  return record;
}

std::vector<FrameRecord> read_frame_records(const fs::path& out_dir) {
  std::vector<FrameRecord> records;
  const fs::path root = out_dir / kRecordsDir;
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return records;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    const fs::path& path = entry.path();
    if (!entry.is_regular_file() || path.extension() != ".json" || path.filename().string().front() == '.') continue;
    FrameRecord record = parse_frame_record(read_file(path), path);
    if (path.lexically_normal() != (out_dir / record_file(record.scene_id, record.image_id)).lexically_normal()) {
      throw Error("the frame record " + path.string() + " holds scene " + std::to_string(record.scene_id) + " image " +
                  std::to_string(record.image_id) + ", which belongs elsewhere; delete it and render that frame again.");
    }
    records.push_back(std::move(record));
  }
  std::sort(records.begin(), records.end(), [](const FrameRecord& a, const FrameRecord& b) {
    return std::make_pair(a.scene_id, a.image_id) < std::make_pair(b.scene_id, b.image_id);
  });
  return records;
}

}  // namespace ttool::render::dataset
