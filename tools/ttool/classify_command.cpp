// `ttool classify`: ranks a library's tools for one image with a model from `ttool train`
// (docs/classifier.md); with --camera and --init it also settles the size by the contour fit.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "commands.hpp"
#include "ttool/core/camera_io.hpp"
#include "ttool/core/error.hpp"
#include "ttool/core/library.hpp"
#include "ttool/core/pose_formats.hpp"
#include "ttool/track/classifier.hpp"
#include "ttool/track/size_settling.hpp"

namespace ttool::cli {

namespace {

struct ClassifyOptions {
  std::string model;
  std::string library;
  std::string image;
  int top = 0;
  std::string camera;
  std::string init;
};

// Every library tool once: the classifier's labels in its order, then the tools it was not
// trained on (probability 0), so the user sees the whole library.
std::vector<track::RankedTool> rank_library(const std::vector<track::RankedTool>& ranked, const ToolLibrary& library,
                                            const std::string& model) {
  for (const auto& r : ranked)
    if (!library.contains(r.tool_id))
      throw Error("--model " + model + " was trained on " + r.tool_id + ", which is not in --library " +
                  library.root().string() + "; give the library the model was trained for.");
  std::vector<track::RankedTool> all = ranked;
  for (const std::string& id : library.ids()) {
    bool known = false;
    for (const auto& r : ranked) known = known || r.tool_id == id;
    if (!known) all.push_back({id, 0.0});
  }
  return all;
}

void print_ranking(const char* title, const std::vector<track::RankedTool>& ranking, int top) {
  std::printf("%s\n", title);
  const int n = top > 0 ? std::min<int>(top, ranking.size()) : static_cast<int>(ranking.size());
  for (int i = 0; i < n; ++i) std::printf("  %2d  %-40s %.4f\n", i + 1, ranking[i].tool_id.c_str(), ranking[i].probability);
}

int run_classify(const ClassifyOptions& o) {
  const ToolLibrary library = ToolLibrary::open(o.library);
  const cv::Mat bgr = cv::imread(o.image, cv::IMREAD_COLOR);
  if (bgr.empty()) throw Error("--image " + o.image + " cannot be read; give a JPEG or PNG file.");
  if (o.camera.empty() != o.init.empty())
    throw Error("--camera and --init go together; give both to settle the size by the contour fit, or neither.");
  const track::ToolClassifier classifier = track::ToolClassifier::load(o.model);
  const auto t0 = std::chrono::steady_clock::now();
  const auto ranked = rank_library(classifier.rank(bgr), library, o.model);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  print_ranking("classifier:", ranked, o.top);
  std::printf("(%.1f ms, %dx%d input)\n", ms, classifier.input_size(), classifier.input_size());
  if (o.camera.empty()) return 0;

  const Camera camera = read_opencv_camera_yaml(o.camera);
  const Pose initial = read_pose_file(o.init);
  const track::SettledRanking settled = track::settle_size(ranked, library, camera, initial, bgr);
  if (settled.candidates.empty()) {
    std::printf("classifier plus fit: no other %s among the top candidates; the ranking stands.\n", settled.typology.c_str());
    return 0;
  }
  for (const auto& c : settled.candidates)
    std::printf("  fit %-40s contour score %.4f\n", c.tool_id.c_str(), c.fit_score);
  print_ranking("classifier plus fit:", settled.with_fit, o.top);
  return 0;
}

}  // namespace

void register_classify(CLI::App& app) {
  auto options = std::make_shared<ClassifyOptions>();
  CLI::App* cmd = app.add_subcommand("classify", "Rank the library's tools for one image with a trained classifier");
  cmd->add_option("--model", options->model, "Model folder of `ttool train` (or its model.onnx)")->required();
  cmd->add_option("--library", options->library, "Tool library the model was trained for")->required();
  cmd->add_option("--image", options->image, "The image: an onboard frame (its centre square is classified) or a crop")->required();
  cmd->add_option("--top", options->top, "Print only the K most probable tools (0: all)")->capture_default_str();
  cmd->add_option("--camera", options->camera, "OpenCV YAML calibration of the image's camera, to settle the size by the fit");
  cmd->add_option("--init", options->init, "Initial pose T_cm ({\"T_cm\": [...]} JSON, mm) the candidates are refined from");
  on_run(cmd, [options] { return run_classify(*options); });
}

}  // namespace ttool::cli
