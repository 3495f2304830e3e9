#pragma once
// The contract between the scene recipes (which decide what one dataset image shows and render
// it) and the dataset writers (BOP, ImageFolder, COCO, mosaic) that lay the images out on disk.
// Recipes never touch the output layout; writers never decide what is rendered.
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ttool/core/camera.hpp"
#include "ttool/render/render.hpp"

namespace ttool::render {

// One labelled tool in one image.
struct FrameInstance {
  std::string tool_id;            // the tool library id
  int obj_id = 0;                 // BOP object id: 1-based position of tool_id in DatasetInfo::tool_ids
  std::uint16_t instance_id = 0;  // the value this tool holds in RenderOutput::instance_mask
  Eigen::Isometry3d camera_from_model = Eigen::Isometry3d::Identity();  // mm, OpenCV camera axes
};

// One finished dataset image with everything the writers need.
struct DatasetFrame {
  // The unit the train/val split is made on: a scene (classifier, capture) or a whole sequence,
  // never a single frame, because neighbouring frames of one scene leak into each other.
  int scene_id = 0;  // BOP scene id
  int image_id = 0;  // BOP im_id, unique within the scene
  bool is_validation = false;
  // The camera of the written image (after any resize or crop). Camera has no default, so a
  // 1×1 placeholder keeps DatasetFrame default-constructible; recipes always set it.
  Camera camera = Camera::pinhole(1, 1, 1.0, 1.0, 0.0, 0.0);
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();  // mm
  std::vector<FrameInstance> instances;
  // The rendered channels at the written resolution (masks, depth, full_masks per instance id).
  RenderOutput render;
  // The final 8-bit sRGB pixels, 3 per pixel, after tone mapping and post-augmentation: this,
  // not render.rgb, is what the image files hold.
  std::vector<std::uint8_t> rgb8;
};

// What is common to a whole dataset.
struct DatasetInfo {
  std::filesystem::path out_dir;
  std::string recipe_name;              // e.g. "classifier"
  std::vector<std::string> tool_ids;    // every tool that may appear, in obj_id order
  std::filesystem::path library_root;   // the tool library the models come from
  std::string rgb_extension = ".png";   // ".png" or ".jpg"
  int jpeg_quality = 95;
  bool write_bop = true;
  bool write_classify = false;          // ImageFolder under OUT/classify/{train,val}/<tool_id>/
  bool write_coco = false;              // COCO instances + labels.txt
  double depth_mm_per_unit = 0.1;       // BOP depth_scale
  // The nominal camera for OUT/bop/camera.json. Frames may differ from it (mount jitter, crops):
  // scene_camera.json holds each frame's own camera. Absent: the first frame's camera is used.
  std::optional<Camera> camera;
  // BOP split folders under OUT/bop/: training scenes and validation scenes (is_validation).
  std::string bop_train_split = "train_pbr";
  std::string bop_val_split = "val_pbr";
};

}  // namespace ttool::render
