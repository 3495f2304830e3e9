// DatasetWriter::finalize: every aggregate file, rebuilt from the records on disk.
#include <fmt/format.h>

#include <map>

#include "bop_camera.hpp"
#include "bop_json_layout.hpp"
#include "dataset_layout.hpp"
#include "frame_record.hpp"
#include "image_codec.hpp"
#include "mosaic.hpp"
#include "stale_temporaries.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/camera_io.hpp"
#include "ttool/core/error.hpp"
#include "ttool/core/file_lock.hpp"
#include "ttool/render/dataset_writer.hpp"

namespace ttool::render {
namespace fs = std::filesystem;
using dataset::FrameRecord;

namespace {

using Records = std::vector<FrameRecord>;

// The split is made per scene, so every frame of a scene must agree on it.
void check_scene_splits(const Records& records, const fs::path& out) {
  std::map<int, bool> split_of_scene;
  for (const FrameRecord& r : records) {
    const auto [it, inserted] = split_of_scene.emplace(r.scene_id, r.is_validation);
    if (!inserted && it->second != r.is_validation) {
      throw Error(fmt::format("scene {} has both training and validation frames in {}; the recipe must set "
                              "is_validation per scene, so delete that scene's records and render it again.",
                              r.scene_id, (out / dataset::kRecordsDir).string()));
    }
  }
}

void write_bop_scenes(const DatasetInfo& info, const Records& records) {
  std::size_t begin = 0;
  while (begin < records.size()) {
    std::size_t end = begin;
    while (end < records.size() && records[end].scene_id == records[begin].scene_id) ++end;
    std::vector<std::pair<int, nlohmann::json>> gt, camera, gt_info;
    for (std::size_t i = begin; i < end; ++i) {
      const FrameRecord& r = records[i];
      gt.emplace_back(r.image_id, r.json["scene_gt"]);
      camera.emplace_back(r.image_id, r.json["scene_camera"]);
      gt_info.emplace_back(r.image_id, r.json["scene_gt_info"]);
    }
    const fs::path dir = info.out_dir / dataset::bop_scene_dir(info, records[begin].is_validation, records[begin].scene_id);
    write_file_atomic(dir / "scene_gt.json", dataset::keyed_json_text(gt));
    write_file_atomic(dir / "scene_camera.json", dataset::keyed_json_text(camera));
    write_file_atomic(dir / "scene_gt_info.json", dataset::keyed_json_text(gt_info));
    begin = end;
  }
}

std::string labels_text(const DatasetInfo& info) {
  std::string text;
  for (const std::string& id : info.tool_ids) text += id + "\n";
  return text;
}

void write_coco(const DatasetInfo& info, const std::vector<std::string>& typologies, const Records& records) {
  nlohmann::json categories = nlohmann::json::array();
  for (std::size_t i = 0; i < info.tool_ids.size(); ++i) {
    categories.push_back({{"id", static_cast<int>(i) + 1},
                          {"name", info.tool_ids[i]},
                          {"supercategory", i < typologies.size() ? typologies[i] : "tool"}});
  }
  for (const bool val : {false, true}) {
    nlohmann::json images = nlohmann::json::array();
    nlohmann::json annotations = nlohmann::json::array();
    for (const FrameRecord& r : records) {
      if (r.is_validation != val) continue;
      const int image_id = static_cast<int>(images.size()) + 1;
      images.push_back({{"id", image_id},
                        {"file_name", r.json["rgb_file"]},
                        {"width", r.width},
                        {"height", r.height},
                        {"bop_scene_id", r.scene_id},
                        {"bop_im_id", r.image_id}});
      for (nlohmann::json annotation : r.json["coco_annotations"]) {
        annotation["id"] = static_cast<int>(annotations.size()) + 1;
        annotation["image_id"] = image_id;
        annotations.push_back(std::move(annotation));
      }
    }
    const nlohmann::json coco = {
        {"info", {{"description", "ttool synthetic dataset, recipe " + info.recipe_name}, {"version", "1"}}},
        {"licenses", nlohmann::json::array()},
        {"categories", categories},
        {"images", images},
        {"annotations", annotations}};
    write_file_atomic(info.out_dir / "coco" / (val ? "instances_val.json" : "instances_train.json"),
                      dataset::object_with_listed_arrays(coco));
  }
  write_file_atomic(info.out_dir / "coco" / "labels.txt", labels_text(info));
}

void write_mosaic(const DatasetInfo& info, const Records& records) {
  std::vector<dataset::Image8> thumbnails;
  for (const std::size_t i : dataset::mosaic_picks(records.size())) {
    thumbnails.push_back(dataset::decode_image8(info.out_dir / records[i].json["thumbnail_file"].get<std::string>()));
  }
  const fs::path path = info.out_dir / dataset::kMosaicFile;
  write_file_atomic(path, dataset::encode_image8(dataset::tile_mosaic(thumbnails), path, 90));
}

}  // namespace

void DatasetWriter::finalize() const {
  const FileLock lock(info_.out_dir / dataset::kLockFile, FileLock::Mode::exclusive);
  const Records records = dataset::read_frame_records(info_.out_dir);
  check_scene_splits(records, info_.out_dir);
  if (info_.write_bop) {
    if (!info_.camera && !records.empty()) {
      const FrameRecord& first = records.front();
      const Camera camera = camera_from_bop_json(first.json["scene_camera"], record_path(first.scene_id, first.image_id).string(),
                                                 std::array<int, 2>{first.width, first.height});
      write_file_atomic(info_.out_dir / "bop" / "camera.json", dataset::bop_camera_json_text(camera, info_.depth_mm_per_unit));
    }
    write_bop_scenes(info_, records);
  }
  if (info_.write_coco) write_coco(info_, typologies_, records);
  if (info_.write_classify) write_file_atomic(info_.out_dir / "classify" / "labels.txt", labels_text(info_));
  if (!records.empty()) write_mosaic(info_, records);
  dataset::remove_stale_temporaries(info_.out_dir, records);
}

}  // namespace ttool::render
