#pragma once
// The tool classifier's runtime (issue 8): the network `ttool train` exports (model.onnx,
// labels.txt, classifier.json; docs/classifier.md), run with OpenCV DNN on the CPU, ranks the
// tools a frame shows. Preprocessing repeats recipes/train/train_classifier.py's preprocess().
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace ttool::track {

struct RankedTool {
  std::string tool_id;
  double probability = 0.0;
};

class ToolClassifier {
 public:
  // `path` is the model folder, or its model.onnx (labels.txt and classifier.json beside it).
  // Throws ttool::Error naming the missing or malformed file.
  static ToolClassifier load(const std::filesystem::path& path);

  ~ToolClassifier();
  ToolClassifier(ToolClassifier&&) noexcept;
  ToolClassifier& operator=(ToolClassifier&&) noexcept;

  // Every label with its probability, most probable first (ties: labels.txt order). `bgr` is
  // CV_8UC3 of any size: its centre square, or for a camera frame the square classifier.json's
  // crop names, is resized to the network input.
  std::vector<RankedTool> rank(const cv::Mat& bgr) const;
  // The softmax output in labels.txt order.
  std::vector<double> probabilities(const cv::Mat& bgr) const;

  // The network input: that square, area-resized, RGB, ImageNet-normalised, NCHW float.
  cv::Mat preprocess(const cv::Mat& bgr) const;

  const std::vector<std::string>& labels() const;
  int input_size() const;

 private:
  struct State;
  explicit ToolClassifier(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace ttool::track
