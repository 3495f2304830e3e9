// DatasetWriter::write_frame: every per-frame file, then the record.
#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "bop_camera.hpp"
#include "dataset_layout.hpp"
#include "frame_record.hpp"
#include "image_codec.hpp"
#include "mask_statistics.hpp"
#include "mosaic.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"
#include "ttool/core/pose_formats.hpp"
#include "ttool/render/dataset_writer.hpp"
#include "ttool/render/image_output.hpp"

namespace ttool::render {
namespace fs = std::filesystem;

namespace {

std::string frame_name(const DatasetFrame& frame) {
  return fmt::format("dataset frame (scene {}, image {})", frame.scene_id, frame.image_id);
}

void check_frame(const DatasetInfo& info, const DatasetFrame& frame) {
  const std::string name = frame_name(frame);
  if (frame.scene_id < 0 || frame.scene_id > dataset::kMaxId || frame.image_id < 0 || frame.image_id > dataset::kMaxId) {
    throw Error(fmt::format("the {} has an id outside [0, {}], which BOP's 6-digit names cannot hold; renumber it.", name,
                            dataset::kMaxId));
  }
  const RenderOutput& r = frame.render;
  const std::size_t pixels = static_cast<std::size_t>(std::max(r.width, 0)) * static_cast<std::size_t>(std::max(r.height, 0));
  if (r.width < 1 || r.height < 1 || r.width != frame.camera.width() || r.height != frame.camera.height()) {
    throw Error(fmt::format("the {} is rendered at {}×{} but its camera is {}×{}; give the camera of the written image.",
                            name, r.width, r.height, frame.camera.width(), frame.camera.height()));
  }
  if (frame.rgb8.size() != pixels * 3 || r.instance_mask.size() != pixels || r.depth_z.size() != pixels) {
    throw Error(fmt::format("the {} lacks complete rgb8, instance mask or depth_z channels; pass a complete render.", name));
  }
  std::set<std::uint16_t> ids;
  for (const FrameInstance& instance : frame.instances) {
    const auto index = static_cast<std::size_t>(instance.obj_id - 1);
    if (instance.obj_id < 1 || index >= info.tool_ids.size() || info.tool_ids[index] != instance.tool_id) {
      throw Error(fmt::format("the {} labels tool \"{}\" with obj_id {}, which is not its 1-based position in the "
                              "dataset's tool list; set obj_id from DatasetInfo::tool_ids.",
                              name, instance.tool_id, instance.obj_id));
    }
    if (instance.instance_id == 0 || !ids.insert(instance.instance_id).second) {
      throw Error(fmt::format("the {} has instance id {} more than once or as 0; give every tool its own non-zero id.",
                              name, instance.instance_id));
    }
    const auto full = r.full_masks.find(instance.instance_id);
    if (full != r.full_masks.end() && full->second.size() != pixels) {
      throw Error(fmt::format("the {} has a full mask of the wrong size for instance {}; pass a complete render.", name,
                              instance.instance_id));
    }
    if (info.write_bop && full == r.full_masks.end()) {
      throw Error(fmt::format("the {} has no full silhouette for instance {}, which BOP's mask/ needs; render with "
                              "RenderOptions::full_object_masks = true.",
                              name, instance.instance_id));
    }
  }
}

// The one tool a classification image shows, or empty when it shows none or several.
std::string single_tool(const DatasetFrame& frame) {
  std::set<std::string> tools;
  for (const FrameInstance& instance : frame.instances) tools.insert(instance.tool_id);
  return tools.size() == 1 ? *tools.begin() : std::string();
}

}  // namespace

void DatasetWriter::write_frame(const DatasetFrame& frame) const {
  check_frame(info_, frame);
  const RenderOutput& r = frame.render;
  const int w = r.width;
  const int h = r.height;
  const bool val = frame.is_validation;
  const fs::path& out = info_.out_dir;

  dataset::Image8 rgb{w, h, 3, frame.rgb8};
  const std::string rgb_bytes = dataset::encode_image8(rgb, "rgb" + info_.rgb_extension, info_.jpeg_quality);
  const std::vector<std::uint16_t> depth_units = dataset::depth_png_units(r.depth_z, info_.depth_mm_per_unit);

  nlohmann::json scene_gt = nlohmann::json::array();
  nlohmann::json gt_info = nlohmann::json::array();
  nlohmann::json coco = nlohmann::json::array();
  nlohmann::json tool_ids = nlohmann::json::array();
  for (std::size_t gt = 0; gt < frame.instances.size(); ++gt) {
    const FrameInstance& instance = frame.instances[gt];
    const std::vector<std::uint8_t> visible = r.visible_mask(instance.instance_id);
    const auto full_it = r.full_masks.find(instance.instance_id);
    // Without full silhouettes (BOP off) the visible mask stands in for the silhouette.
    const std::vector<std::uint8_t>& full = full_it != r.full_masks.end() ? full_it->second : visible;

    nlohmann::json pose = to_bop_json(Pose(instance.camera_from_model));
    pose["obj_id"] = instance.obj_id;
    scene_gt.push_back(pose);
    gt_info.push_back(dataset::bop_gt_info(full, visible, depth_units, w, h));
    tool_ids.push_back(instance.tool_id);

    const dataset::MaskExtent extent = dataset::measure_mask(visible, w, h);
    if (extent.count > 0) {
      const auto box = dataset::coco_bbox(extent);
      coco.push_back({{"bop_gt_idx", gt},
                      {"category_id", instance.obj_id},
                      {"bbox", box},
                      {"area", extent.count},
                      {"iscrowd", 0},
                      {"segmentation", dataset::coco_rle(visible, w, h)}});
    }
    if (info_.write_bop) {
      const int g = static_cast<int>(gt);
      write_binary_mask_png(out / dataset::bop_mask_file(info_, "mask", val, frame.scene_id, frame.image_id, g), full, w, h);
      write_binary_mask_png(out / dataset::bop_mask_file(info_, "mask_visib", val, frame.scene_id, frame.image_id, g),
                            visible, w, h);
    }
  }

  nlohmann::json rgb_file = nullptr;
  if (info_.write_bop) {
    const fs::path rgb_path = dataset::bop_rgb_file(info_, val, frame.scene_id, frame.image_id);
    write_file_atomic(out / rgb_path, rgb_bytes);
    write_depth_png(out / dataset::bop_depth_file(info_, val, frame.scene_id, frame.image_id), r, DepthKind::z,
                    info_.depth_mm_per_unit);
    rgb_file = rgb_path.generic_string();
  }
  nlohmann::json classify_file = nullptr;
  const std::string tool = single_tool(frame);
  if (info_.write_classify && !tool.empty()) {
    const fs::path path = dataset::classify_file(info_, val, tool, frame.scene_id, frame.image_id);
    write_file_atomic(out / path, rgb_bytes);
    classify_file = path.generic_string();
  }
  const fs::path thumbnail = dataset::thumbnail_file(frame.scene_id, frame.image_id);
  write_file_atomic(out / thumbnail, dataset::encode_image8(dataset::make_thumbnail(frame), thumbnail, 95));

  const nlohmann::json record = {
      {"format", dataset::kRecordFormat},
      {"version", dataset::kRecordVersion},
      {"scene_id", frame.scene_id},
      {"image_id", frame.image_id},
      {"is_validation", frame.is_validation},
      {"width", w},
      {"height", h},
      {"rgb_file", rgb_file},
      {"classify_file", classify_file},
      {"thumbnail_file", thumbnail.generic_string()},
      {"tool_ids", tool_ids},
      {"scene_camera", dataset::bop_scene_camera(frame.camera, info_.depth_mm_per_unit, frame.world_from_camera)},
      {"scene_gt", scene_gt},
      {"scene_gt_info", gt_info},
      {"coco_annotations", coco},
  };
  write_file_atomic(record_path(frame.scene_id, frame.image_id), record.dump() + "\n");
}

}  // namespace ttool::render
