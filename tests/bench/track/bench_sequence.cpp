#include "bench_sequence.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "ttool/core/camera_io.hpp"
#include "ttool/core/error.hpp"
#include "ttool/core/pose_formats.hpp"

namespace ttool::bench {

namespace fs = std::filesystem;

namespace {

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("{} cannot be read; render the set again (or check --dataset).", path.string()));
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{} is not valid JSON ({}); render the set again.", path.string(), e.what()));
  }
}

}  // namespace

Camera read_dataset_camera(const fs::path& dataset) {
  const fs::path path = dataset / "bop/camera.json";
  return camera_from_bop_json(read_json(path), path.string());
}

std::vector<int> dataset_scenes(const fs::path& dataset) {
  std::vector<int> scenes;
  const fs::path records = dataset / "records";
  if (!fs::is_directory(records))
    throw Error(fmt::format("{} has no records/ folder; --dataset must be the --out folder of `ttool render`.", dataset.string()));
  for (const auto& entry : fs::directory_iterator(records)) {
    if (entry.is_directory()) scenes.push_back(std::stoi(entry.path().filename().string()));
  }
  std::sort(scenes.begin(), scenes.end());
  return scenes;
}

Sequence read_sequence(const fs::path& dataset, int scene_id) {
  Sequence sequence;
  sequence.scene_id = scene_id;
  const fs::path folder = dataset / fmt::format("records/{:06d}", scene_id);
  std::vector<fs::path> records;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name.size() == 11 && entry.path().extension() == ".json") records.push_back(entry.path());
  }
  std::sort(records.begin(), records.end());
  for (std::size_t i = 0; i < records.size(); ++i) {
    const nlohmann::json record = read_json(records[i]);
    if (record.at("image_id").get<std::size_t>() != i)
      throw Error(fmt::format("{} follows a missing frame {}; render the set again with --resume.", records[i].string(), i));
    const auto& tools = record.at("tool_ids");
    if (tools.size() != 1 || record.at("scene_gt").size() != 1)
      throw Error(fmt::format("{} shows {} tools; the tracker benchmark needs sequences of one tool.", records[i].string(), tools.size()));
    const std::string tool = tools.at(0).get<std::string>();
    if (sequence.tool_id.empty()) sequence.tool_id = tool;
    if (tool != sequence.tool_id)
      throw Error(fmt::format("{} shows {} where its sequence shows {}; render the set again.", records[i].string(), tool, sequence.tool_id));
    SequenceFrame frame;
    frame.rgb = dataset / record.at("rgb_file").get<std::string>();
    frame.truth = pose_from_bop_json(record.at("scene_gt").at(0), records[i].string());
    if (record.contains("scene_gt_info") && !record.at("scene_gt_info").empty())
      frame.visible_fraction = record.at("scene_gt_info").at(0).value("visib_fract", 1.0);
    sequence.frames.push_back(frame);
  }
  return sequence;
}

}  // namespace ttool::bench
