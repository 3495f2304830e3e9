#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>
#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"
#include "ttool/track/classifier.hpp"

namespace ttool::track {

struct ToolClassifier::State {
  // forward() changes the net's internal buffers, so a const rank() needs it mutable; one
  // classifier must therefore not be used from two threads at once.
  mutable cv::dnn::Net net;
  std::vector<std::string> labels;
  int input_size = 0;
  cv::Scalar mean, std;
  // classifier.json's crop: frames of `frame` size (or its aspect) are cut to `region` (the render
  // recipe's output.crop); other images, and every image without a region, give their centre square.
  cv::Size frame;
  std::optional<cv::Rect> region;
  // classifier.json's flip_average: the probabilities are the mean of the image's and its
  // mirror's (the training flips images left-right, and the onboard view is symmetric about
  // its vertical axis).
  bool flip_average = false;
};

namespace {

std::vector<std::string> read_labels(const std::filesystem::path& path) {
  std::istringstream lines(read_file(path));
  std::vector<std::string> labels;
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) labels.push_back(line);
  }
  if (labels.size() < 2)
    throw Error(path.string() + " lists " + std::to_string(labels.size()) +
                " tool(s); give the labels.txt `ttool train` wrote (one tool id per line, at least 2).");
  return labels;
}

cv::Scalar read_triplet(const nlohmann::json& j, const char* key, const std::filesystem::path& file) {
  if (!j.contains(key) || !j[key].is_array() || j[key].size() != 3)
    throw Error(file.string() + ": '" + key + "' must be a list of 3 numbers (RGB); rewrite it with `ttool train`.");
  return cv::Scalar(j[key][0].get<double>(), j[key][1].get<double>(), j[key][2].get<double>());
}

// "centre_square", or {"frame": [W, H], "region": [x, y, side, side]} inside that frame.
void read_crop(const nlohmann::json& meta, const std::filesystem::path& file, cv::Size& frame, std::optional<cv::Rect>& region) {
  const nlohmann::json& crop = meta.contains("crop") ? meta["crop"] : nlohmann::json();
  if (crop.is_string() && crop.get<std::string>() == "centre_square") return;
  const auto integers = [](const nlohmann::json& j, std::size_t n) {
    if (!j.is_array() || j.size() != n) return false;
    for (const auto& v : j)
      if (!v.is_number_integer()) return false;
    return true;
  };
  if (crop.is_object() && crop.contains("frame") && crop.contains("region") && integers(crop["frame"], 2) && integers(crop["region"], 4)) {
    frame = cv::Size(crop["frame"][0].get<int>(), crop["frame"][1].get<int>());
    const cv::Rect r(crop["region"][0].get<int>(), crop["region"][1].get<int>(), crop["region"][2].get<int>(),
                     crop["region"][3].get<int>());
    if (r.width > 0 && r.width == r.height && r.x >= 0 && r.y >= 0 && r.x + r.width <= frame.width && r.y + r.height <= frame.height) {
      region = r;
      return;
    }
  }
  throw Error(file.string() + ": 'crop' must be \"centre_square\" or {\"frame\": [W, H], \"region\": [x, y, side, side]} "
              "with the square inside the frame; rewrite it with `ttool train` (docs/classifier.md).");
}

// The square the network sees. A frame of the camera's size is cut to the render recipe's crop,
// and a frame of its aspect at another resolution (two scales within 1 %) is the same view, so
// the region scales with it; a render is that crop already. Without a region, or for any other
// image, the centre square: a 1280x720 onboard frame gives its 720x720 centre, the default
// recipe's crop. Rounded as train_classifier.py's classifier_square() rounds, kept inside the image.
cv::Rect classifier_square(cv::Size image, cv::Size frame, const std::optional<cv::Rect>& region) {
  const double sx = region ? static_cast<double>(image.width) / frame.width : 0.0;
  const double sy = region ? static_cast<double>(image.height) / frame.height : 0.0;
  if (region && std::abs(sx - sy) <= 0.01 * sx) {
    const auto rounded = [](double v) { return static_cast<int>(std::floor(v + 0.5)); };
    const int side = std::min({rounded(region->width * std::min(sx, sy)), image.width, image.height});
    return {std::min(rounded(region->x * sx), image.width - side), std::min(rounded(region->y * sy), image.height - side), side, side};
  }
  const int side = std::min(image.width, image.height);
  return {(image.width - side) / 2, (image.height - side) / 2, side, side};
}

}  // namespace

ToolClassifier::ToolClassifier(std::unique_ptr<State> state) : state_(std::move(state)) {}
ToolClassifier::~ToolClassifier() = default;
ToolClassifier::ToolClassifier(ToolClassifier&&) noexcept = default;
ToolClassifier& ToolClassifier::operator=(ToolClassifier&&) noexcept = default;

ToolClassifier ToolClassifier::load(const std::filesystem::path& path) {
  const bool is_file = std::filesystem::is_regular_file(path);
  const std::filesystem::path dir = is_file ? path.parent_path() : path;
  const std::filesystem::path onnx = is_file ? path : dir / "model.onnx";
  if (!std::filesystem::is_regular_file(onnx))
    throw Error("--model " + path.string() + " has no model.onnx; give the --out folder of `ttool train` or its model.onnx.");
  const std::filesystem::path meta_path = dir / "classifier.json";
  nlohmann::json meta;
  try {
    meta = nlohmann::json::parse(read_file(meta_path));
  } catch (const nlohmann::json::exception&) {
    throw Error(meta_path.string() + " is not valid JSON; rewrite it with `ttool train` (docs/classifier.md).");
  }
  if (meta.value("format_version", 0) != 1)
    throw Error(meta_path.string() + " has format_version " + meta.value("format_version", nlohmann::json(nullptr)).dump() +
                "; this ttool reads 1, so retrain with `ttool train`.");
  if (meta.value("channel_order", "") != "RGB" || meta.value("resize", "") != "area" || meta.value("output", "") != "softmax")
    throw Error(meta_path.string() +
                " asks for a preprocessing this runtime does not do; it needs RGB, area and softmax (docs/classifier.md).");
  auto state = std::make_unique<State>();
  read_crop(meta, meta_path, state->frame, state->region);
  if (meta.contains("flip_average") && !meta["flip_average"].is_boolean())
    throw Error(meta_path.string() + ": 'flip_average' must be true or false; rewrite it with `ttool train`.");
  state->flip_average = meta.value("flip_average", false);
  state->input_size = meta.value("input_size", 0);
  if (state->input_size < 16 || state->input_size > 1024)
    throw Error(meta_path.string() + ": input_size must be 16..1024 px; rewrite it with `ttool train`.");
  state->mean = read_triplet(meta, "mean", meta_path);
  state->std = read_triplet(meta, "std", meta_path);
  state->labels = read_labels(dir / "labels.txt");
  try {
    state->net = cv::dnn::readNetFromONNX(onnx.string());
  } catch (const cv::Exception& e) {
    throw Error(onnx.string() + " cannot be read by OpenCV DNN (" + e.err + "); export it again with `ttool train`.");
  }
  state->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  state->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  ToolClassifier classifier(std::move(state));
  // One dry run checks that the output has one probability per label, at load and not mid-track.
  const cv::Mat probe(classifier.input_size(), classifier.input_size(), CV_8UC3, cv::Scalar::all(128));
  const std::size_t outputs = classifier.probabilities(probe).size();
  if (outputs != classifier.labels().size())
    throw Error(onnx.string() + " gives " + std::to_string(outputs) + " outputs but " + (dir / "labels.txt").string() +
                " lists " + std::to_string(classifier.labels().size()) + " tools; keep the files of one `ttool train` run together.");
  return classifier;
}

cv::Mat ToolClassifier::preprocess(const cv::Mat& bgr) const {
  if (bgr.empty() || bgr.type() != CV_8UC3)
    throw Error("the classifier needs an 8-bit, 3-channel BGR image; convert the frame with cv::cvtColor first.");
  const cv::Rect square = classifier_square(bgr.size(), state_->frame, state_->region);
  const int side = square.width;
  cv::Mat resized;
  if (side == state_->input_size)
    resized = bgr(square);
  else
    cv::resize(bgr(square), resized, cv::Size(state_->input_size, state_->input_size), 0, 0, cv::INTER_AREA);
  std::vector<cv::Mat> bgr_planes;
  cv::split(resized, bgr_planes);
  // NCHW, RGB: each plane is written straight into the blob, (v / 255 - mean) / std per channel.
  const int size = state_->input_size;
  cv::Mat blob({1, 3, size, size}, CV_32F);
  for (int c = 0; c < 3; ++c) {
    cv::Mat plane(size, size, CV_32F, blob.ptr<float>(0, c));
    const double alpha = 1.0 / (255.0 * state_->std[c]);
    bgr_planes[2 - c].convertTo(plane, CV_32F, alpha, -state_->mean[c] / state_->std[c]);
  }
  return blob;
}

std::vector<double> ToolClassifier::probabilities(const cv::Mat& bgr) const {
  cv::Mat blob = preprocess(bgr);
  std::vector<double> p;
  const auto add = [&](const cv::Mat& input, double weight) {
    state_->net.setInput(input);
    const cv::Mat flat = state_->net.forward().reshape(1, 1);
    p.resize(static_cast<std::size_t>(flat.cols), 0.0);
    for (int i = 0; i < flat.cols; ++i) p[static_cast<std::size_t>(i)] += weight * flat.at<float>(0, i);
  };
  if (!state_->flip_average) {
    add(blob, 1.0);
    return p;
  }
  cv::Mat mirrored(blob.dims, blob.size.p, CV_32F);
  const int size = state_->input_size;
  for (int c = 0; c < 3; ++c) {
    const cv::Mat plane(size, size, CV_32F, blob.ptr<float>(0, c));
    cv::Mat out(size, size, CV_32F, mirrored.ptr<float>(0, c));
    cv::flip(plane, out, 1);
  }
  add(blob, 0.5);
  add(mirrored, 0.5);
  return p;
}

std::vector<RankedTool> ToolClassifier::rank(const cv::Mat& bgr) const {
  const std::vector<double> p = probabilities(bgr);
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a] > p[b]; });
  std::vector<RankedTool> ranked;
  for (std::size_t i : order) ranked.push_back({state_->labels[i], p[i]});
  return ranked;
}

const std::vector<std::string>& ToolClassifier::labels() const { return state_->labels; }
int ToolClassifier::input_size() const { return state_->input_size; }

}  // namespace ttool::track
