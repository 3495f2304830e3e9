#include "ttool/render/dataset_writer.hpp"

#include <cmath>
#include <set>

#include "bop_camera.hpp"
#include "bop_models.hpp"
#include "dataset_layout.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/camera_io.hpp"
#include "ttool/core/error.hpp"
#include "ttool/core/file_lock.hpp"
#include "ttool/core/tool_entry.hpp"

namespace ttool::render {
namespace fs = std::filesystem;

namespace {

void check_info(const DatasetInfo& info) {
  if (info.out_dir.empty()) throw Error("the dataset has no output folder; pass --out DIR.");
  if (info.tool_ids.empty()) throw Error("the dataset lists no tools; give the recipe at least one library tool.");
  std::set<std::string> seen;
  for (const std::string& id : info.tool_ids) {
    validate_tool_id(id, "dataset tool id");
    if (!seen.insert(id).second) throw Error("the dataset lists tool \"" + id + "\" twice; list each tool once.");
  }
  if (info.rgb_extension != ".png" && info.rgb_extension != ".jpg" && info.rgb_extension != ".jpeg") {
    throw Error("the dataset image extension \"" + info.rgb_extension + "\" is not supported; use .png or .jpg.");
  }
  if (!(info.depth_mm_per_unit > 0.0) || !std::isfinite(info.depth_mm_per_unit)) {
    throw Error("the dataset depth scale must be a positive number of mm per unit (BOP depth_scale), e.g. 0.1.");
  }
  if (info.write_coco && !info.write_bop) {
    throw Error("COCO annotations point at the BOP rgb images; turn the BOP writer on to write COCO.");
  }
  for (const std::string* split : {&info.bop_train_split, &info.bop_val_split}) {
    if (split->empty() || split->find('/') != std::string::npos || split->front() == '.' || *split == "models") {
      throw Error("the BOP split folder \"" + *split + "\" is not a plain folder name; use e.g. train_pbr.");
    }
  }
  if (info.bop_train_split == info.bop_val_split) {
    throw Error("the BOP train and validation splits are both \"" + info.bop_train_split +
                "\"; give validation scenes their own split folder, e.g. val_pbr.");
  }
}

}  // namespace

DatasetWriter::DatasetWriter(DatasetInfo info) : info_(std::move(info)) {
  check_info(info_);
  fs::create_directories(info_.out_dir);
  // finalize() deletes leftover temporaries of shared files under this lock, so shared files are
  // only ever written while holding it.
  const FileLock lock(info_.out_dir / dataset::kLockFile, FileLock::Mode::exclusive);
  if (info_.write_bop) {
    typologies_ = dataset::write_bop_models(info_);
    if (info_.camera) {
      write_file_atomic(info_.out_dir / "bop" / "camera.json",
                        dataset::bop_camera_json_text(*info_.camera, info_.depth_mm_per_unit));
    }
  }
}

fs::path DatasetWriter::record_path(int scene_id, int image_id) const {
  return info_.out_dir / dataset::record_file(scene_id, image_id);
}

bool DatasetWriter::has_frame(int scene_id, int image_id) const {
  std::error_code ec;
  return fs::is_regular_file(record_path(scene_id, image_id), ec);
}

}  // namespace ttool::render
