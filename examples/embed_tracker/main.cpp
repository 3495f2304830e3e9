// The smallest host application of the tracker: open a library tool's tracker model, the onboard
// camera's calibration and the user's initial pose, then feed frames to ttool::track::Tracker and
// print one JSON line per frame (the poses.jsonl format of `ttool track`, docs/tracker.md).
//
//   embed_tracker LIBRARY TOOL_ID CAMERA.yml INIT_POSE.json FRAME [FRAME...]
//
// INIT_POSE.json is BOP-style {"cam_R_m2c": [9], "cam_t_m2c": [3, mm]}; frames are image files.
#include <cstdio>
#include <exception>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "ttool/core/camera_io.hpp"
#include "ttool/core/library.hpp"
#include "ttool/core/pose_formats.hpp"
#include "ttool/track/library_tracker_model.hpp"
#include "ttool/track/tracker.hpp"

int main(int argc, char** argv) {
  if (argc < 6) {
    std::fprintf(stderr, "usage: %s LIBRARY TOOL_ID CAMERA.yml INIT_POSE.json FRAME [FRAME...]\n", argv[0]);
    return 2;
  }
  try {
    const auto library = ttool::ToolLibrary::open(argv[1]);
    std::ifstream init_file(argv[4]);
    if (!init_file) throw std::runtime_error(std::string("cannot read the initial pose ") + argv[4]);
    const ttool::Pose initial_pose = ttool::pose_from_bop_json(nlohmann::json::parse(init_file), argv[4]);
    ttool::track::Tracker tracker(ttool::track::load_tracker_model(library, argv[2]),
                                  ttool::read_opencv_camera_yaml(argv[3]), initial_pose);
    for (int i = 5; i < argc; ++i) {
      const cv::Mat frame = cv::imread(argv[i], cv::IMREAD_COLOR);  // BGR, distorted, the camera's size
      if (frame.empty()) throw std::runtime_error(std::string("cannot read the frame ") + argv[i]);
      const ttool::track::FrameResult r = tracker.process(frame);
      nlohmann::json line = {{"frame", i - 5}, {"status", std::string(ttool::track::to_string(r.status))}, {"score", r.score}};
      for (int row = 0; row < 4; ++row)
        for (int col = 0; col < 4; ++col) line["T_cm"].push_back(r.pose.matrix()(row, col));
      std::printf("%s\n", line.dump().c_str());
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "embed_tracker: %s\n", e.what());
    return 1;
  }
}
