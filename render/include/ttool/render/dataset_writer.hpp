#pragma once
// Lays finished dataset frames out on disk: BOP, ImageFolder, COCO and a contact sheet.
// docs/formats/dataset.md describes every file, field by field.
//
// Each frame writes its own files plus a small per-frame record (OUT/records/); the aggregate
// files (scene_gt.json, COCO JSON, mosaic.jpg, ...) are rebuilt by finalize() from all records on
// disk, sorted by (scene_id, image_id). So frames may be written in any order, by several threads
// or processes (shards into one OUT), across a kill and resume, and after finalize() OUT is
// byte-identical to one run that wrote every frame in order.
#include <filesystem>
#include <string>
#include <vector>

#include "ttool/render/dataset_frame.hpp"

namespace ttool::render {

class DatasetWriter {
 public:
  // Checks `info`, creates OUT, and (under OUT/.lock) writes OUT/bop/camera.json when info.camera
  // is set, and OUT/bop/models/obj_XXXXXX.ply and models_info.json from the tool library.
  // Throws ttool::Error naming the option or file for an unknown tool, a bad extension, etc.
  explicit DatasetWriter(DatasetInfo info);

  const DatasetInfo& info() const { return info_; }

  // True when the frame's record is on disk: the record is written last, so all its files are
  // complete. A frame whose record is missing (a write that was killed) is simply written again.
  bool has_frame(int scene_id, int image_id) const;

  // Writes every per-frame file, each atomically, then the record. Safe to call concurrently for
  // distinct frames, from threads or processes. Throws ttool::Error for an inconsistent frame
  // (sizes, obj_id vs tool_ids, duplicate instance ids, a missing full mask when BOP is on).
  void write_frame(const DatasetFrame& frame) const;

  // Rebuilds every aggregate file from all records on disk, under OUT/.lock, and removes the
  // temporaries that killed writes left behind for frames that are complete.
  void finalize() const;

  // Where the per-frame record of a frame lives.
  std::filesystem::path record_path(int scene_id, int image_id) const;

 private:
  DatasetInfo info_;
  std::vector<std::string> typologies_;  // per tool, obj_id order: COCO's supercategory
};

}  // namespace ttool::render
