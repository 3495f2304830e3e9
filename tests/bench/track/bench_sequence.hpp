#pragma once
// One rendered tracking sequence read back from a `ttool render` dataset (docs/formats/dataset.md):
// the frames' images and their ground-truth poses, which are used for scoring only.
#include <filesystem>
#include <string>
#include <vector>

#include "ttool/core/camera.hpp"
#include "ttool/core/pose.hpp"

namespace ttool::bench {

struct SequenceFrame {
  std::filesystem::path rgb;
  Pose truth;  // T_cm of the tool, mm
  // Share of the tool's silhouette that is not hidden (BOP visib_fract): splits the figures into
  // "in the air" and "in the wood" frames, for scoring only.
  double visible_fraction = 1.0;
};

struct Sequence {
  int scene_id = 0;
  std::string tool_id;
  std::vector<SequenceFrame> frames;  // in image order
};

// The dataset's camera (bop/camera.json, with its distortion).
Camera read_dataset_camera(const std::filesystem::path& dataset);
// The scene ids with records, ascending.
std::vector<int> dataset_scenes(const std::filesystem::path& dataset);
// Scene `scene_id` from its per-frame records; throws ttool::Error naming the record when a frame
// does not show exactly one tool.
Sequence read_sequence(const std::filesystem::path& dataset, int scene_id);

}  // namespace ttool::bench
