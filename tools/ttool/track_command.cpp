// `ttool track`: locks a library tool's model onto a video from the onboard camera and writes
// one pose per frame (docs/tracker.md).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "commands.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/camera_io.hpp"
#include "ttool/core/error.hpp"
#include "ttool/core/library.hpp"
#include "ttool/core/pose_formats.hpp"
#include "ttool/track/classifier.hpp"
#include "ttool/track/frame_io.hpp"
#include "ttool/track/library_tracker_model.hpp"
#include "ttool/track/size_settling.hpp"
#include "ttool/track/tracker.hpp"

namespace ttool::cli {

namespace {

struct TrackOptions {
  std::string library;
  std::string tool;
  std::string classifier;
  std::string camera;
  std::string input;
  std::string init;
  std::string init_units = "m";
  std::string out;
  std::string overlay;
  std::string export_ttool;
  double reset_below = track::TrackerConfig{}.reset_below;
  double freeze_below = track::TrackerConfig{}.freeze_below;
  bool hand_held = false;
  double shake_deg = track::TrackerConfig{}.mount_shake_deg;
  double shake_mm = track::TrackerConfig{}.mount_shake_mm;
};

// BOP-style JSON ({"cam_R_m2c", "cam_t_m2c"} in mm, or a one-entry scene_gt list), ttool's own
// {"T_cm": [...]} record, or TTool's 4×4 text (optionally below a "pose:" line) in `units`.
Pose read_initial_pose(const std::string& path, const std::string& units) {
  const std::string text = read_file(path);
  const std::string source = "--init " + path;
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && (text[first] == '{' || text[first] == '[')) {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception&) {
      throw Error(source + " is not valid JSON; give BOP {\"cam_R_m2c\", \"cam_t_m2c\"} or TTool's 4x4 text.");
    }
    if (j.is_array()) {
      if (j.size() != 1) throw Error(source + " lists " + std::to_string(j.size()) + " poses; give exactly one.");
      j = j.front();
    }
    if (j.contains("T_cm")) return pose_from_json(j, source);
    return pose_from_bop_json(j, source);
  }
  std::string matrix = text;
  if (const auto label = matrix.find("pose:"); label != std::string::npos) matrix = matrix.substr(label + 5);
  return pose_from_ttool_matrix_text(matrix, parse_length_unit(units, "--init-units"), source);
}

std::string pose_line(int frame, const track::FrameResult& r) {
  nlohmann::ordered_json j;
  j["frame"] = frame;
  j["status"] = std::string(track::to_string(r.status));
  j["score"] = r.score;
  std::vector<double> m;
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col) m.push_back(r.pose.matrix()(row, col));
  j["T_cm"] = m;
  return j.dump() + "\n";
}

void print_ranking(const char* title, const std::vector<track::RankedTool>& ranking) {
  std::printf("%s", title);
  for (std::size_t i = 0; i < std::min<std::size_t>(3, ranking.size()); ++i)
    std::printf(" %s %.3f%s", ranking[i].tool_id.c_str(), ranking[i].probability, i + 1 < std::min<std::size_t>(3, ranking.size()) ? "," : "\n");
}

// Without --tool, the first frame is classified and the size settled by the contour fit (issue 8).
std::string choose_tool(const TrackOptions& o, const ToolLibrary& library, const Camera& camera, const Pose& initial,
                        const cv::Mat& first_frame) {
  const track::ToolClassifier classifier = track::ToolClassifier::load(o.classifier);
  const track::SettledRanking settled = track::settle_size(classifier.rank(first_frame), library, camera, initial, first_frame);
  print_ranking("classifier:", settled.classifier);
  print_ranking("classifier plus fit:", settled.with_fit);
  return settled.with_fit.front().tool_id;
}

// The views' contours are perspective contours from their own distance; from a camera much
// nearer (a camera on the tool) the contour generators differ, and the benchmark loses about
// 0.5 mm to that (docs/tracker.md, *View distance*).
void warn_if_views_are_far_from_the_camera(const track::ViewpointModel& model, const Pose& initial, const ToolLibrary& library,
                                           const std::string& id) {
  const double camera_distance = (initial * model.centre_mm).norm();
  const double suited = model.view_distance_for(camera_distance);
  if (std::abs(model.sphere_radius_mm - suited) <= 0.3 * suited) return;
  spdlog::warn("The tracker model's views are {:.0f} mm from the tool but the initial pose puts the camera {:.0f} mm from it; "
               "for the best accuracy run `ttool library prepare-tracker {} --library {} --sphere-radius {:.0f}`.",
               model.sphere_radius_mm, camera_distance, id, library.root().string(), suited);
}

int run_track(const TrackOptions& o) {
  if (!(o.shake_deg > 0.0) || !(o.shake_mm > 0.0))
    throw Error("--shake-deg and --shake-mm must be positive (the camera's vibration on the tool); for a camera not fixed to the tool give --hand-held.");
  const ToolLibrary library = ToolLibrary::open(o.library);
  if (o.tool.empty() && o.classifier.empty())
    throw Error("neither --tool nor --classifier is given; name the tool, or give a model of `ttool train` to classify the first frame.");
  // The small files first, so a typo in one of them is reported before the model is loaded.
  const Camera camera = read_opencv_camera_yaml(o.camera);
  const Pose initial = read_initial_pose(o.init, o.init_units);
  std::optional<track::ViewpointModel> model;
  if (!o.tool.empty()) model = track::load_tracker_model(library, o.tool);
  track::FrameSource source(o.input);
  cv::Mat bgr;
  const bool has_first = source.next(bgr);
  if (!has_first) throw Error("--input " + o.input + " has no frames; give a video or folder with at least one frame.");
  if (!model) model = track::load_tracker_model(library, choose_tool(o, library, camera, initial, bgr));
  warn_if_views_are_far_from_the_camera(*model, initial, library, o.tool.empty() ? std::string("ID") : o.tool);
  track::TrackerConfig config;
  config.reset_below = o.reset_below;
  config.freeze_below = o.freeze_below;
  config.mount_shake_deg = o.shake_deg;
  config.mount_shake_mm = o.shake_mm;
  if (o.hand_held) {  // no mount pose to start from or to hold to: TTool's behaviour
    config.mount_prediction = 0.0;
    config.mount_shake_weight = 0.0;
  }
  track::Tracker tracker(std::move(*model), camera, initial, config);

  std::optional<track::OverlayWriter> overlay;
  if (!o.overlay.empty()) overlay.emplace(o.overlay, source.fps(), cv::Size(camera.width(), camera.height()));

  std::string poses, ttool_poses;
  int frame = 0, tracked = 0;
  double total_ms = 0.0;
  track::FrameResult last;
  for (bool more = has_first; more; more = source.next(bgr)) {
    const auto t0 = std::chrono::steady_clock::now();
    const track::FrameResult r = tracker.process(bgr);
    last = r;
    total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    tracked += r.status == track::TrackStatus::track;
    poses += pose_line(frame, r);
    ttool_poses += fmt::format("frame: {}\npose:\n{}", frame, to_ttool_matrix_text(r.pose, LengthUnit::m));
    if (overlay) overlay->write(track::draw_overlay(bgr, tracker.projected_contour(), r));
    ++frame;
  }
  if (!o.out.empty()) write_file_atomic(o.out, poses);
  if (!o.export_ttool.empty()) write_file_atomic(o.export_ttool, ttool_poses);
  std::printf("%d frames, %d tracked, %.2f ms per frame; final status %s, score %.3f\n", frame, tracked, total_ms / frame,
              std::string(track::to_string(last.status)).c_str(), last.score);
  return 0;
}

}  // namespace

void register_track(CLI::App& app) {
  auto options = std::make_shared<TrackOptions>();
  CLI::App* cmd = app.add_subcommand("track", "Track a library tool in a video from the onboard camera");
  cmd->add_option("--library", options->library, "Tool library folder")->required();
  cmd->add_option("--tool", options->tool, "Tool id (prepare it first with `ttool library prepare-tracker ID`)");
  cmd->add_option("--classifier", options->classifier, "Without --tool: a model of `ttool train`; the first frame picks the tool");
  cmd->add_option("--camera", options->camera, "OpenCV YAML calibration of the camera (e.g. TTool's calibration_orange_A)")->required();
  cmd->add_option("--input", options->input, "Video file or folder of frames, as the camera recorded them (not undistorted)")->required();
  cmd->add_option("--init", options->init, "Initial pose T_cm: TTool 4x4 text, or BOP-style JSON (mm)")->required();
  cmd->add_option("--init-units", options->init_units, "Length unit of a 4x4 text --init: m (TTool) or mm")->capture_default_str();
  cmd->add_option("--out", options->out, "poses.jsonl: one {frame, status, score, T_cm (mm)} per frame");
  cmd->add_option("--overlay", options->overlay, "MPEG-4 video with the projected contour and the status");
  cmd->add_option("--export-ttool", options->export_ttool, "TTool pose file: per frame `frame: i`, `pose:` and the 4x4 in metres");
  cmd->add_option("--reset-below", options->reset_below, "RESET to the initial pose below this mean contour probability")->capture_default_str();
  cmd->add_option("--freeze-below", options->freeze_below, "FREEZE (keep the pose) below this mean contour probability")->capture_default_str();
  cmd->add_flag("--hand-held", options->hand_held,
                "The camera is not fixed to the tool: each frame starts from the last pose, with no mount pose to hold to");
  cmd->add_option("--shake-deg", options->shake_deg, "The camera's vibration on the tool: its turn, degrees (the shake prior)")->capture_default_str();
  cmd->add_option("--shake-mm", options->shake_mm, "The camera's vibration on the tool: its shift, mm (the shake prior)")->capture_default_str();
  on_run(cmd, [options] { return run_track(*options); });
}

}  // namespace ttool::cli
