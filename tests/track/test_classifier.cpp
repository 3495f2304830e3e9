// The tool classifier (issue 8): a tiny training run with recipes/train/train_classifier.py, the
// C++ runtime (OpenCV DNN on the exported ONNX) against PyTorch on the same images, and loading
// errors. Needs Debian's /usr/bin/python3 with torch; skipped, with a message, without it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>

#include "run_command.hpp"
#include "test_data.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"
#include "ttool/track/classifier.hpp"

namespace {

using namespace ttool;
namespace fs = std::filesystem;

const char* const kPython = "/usr/bin/python3";
const std::vector<std::string> kClasses = {"bar_thin", "bar_wide", "disc"};

fs::path script() { return fs::path(TTOOL_SOURCE_DIR) / "recipes/train/train_classifier.py"; }

bool torch_available() {
  static const bool available = test::run_command(std::string(kPython) + " -c 'import torch, torchvision' 2>&1").exit_code == 0;
  return available;
}

// One 32x32 image of class `c`: a noisy background of random brightness and a shape of random
// colour and position; the classes differ in shape only (a thin bar, a wide bar, a disc).
cv::Mat synthetic_image(int c, std::mt19937& rng) {
  std::uniform_int_distribution<int> level(10, 90), colour(130, 255), pos(9, 22), noise(0, 255);
  cv::Mat img(32, 32, CV_8UC3, cv::Scalar::all(level(rng)));
  cv::Mat n(32, 32, CV_8UC3);
  cv::randn(n, cv::Scalar::all(0), cv::Scalar::all(8));
  const cv::Scalar ink(colour(rng), colour(rng), colour(rng));
  const int x = pos(rng), y = pos(rng);
  if (c == 0) cv::rectangle(img, {x - 1, y - 8}, {x + 1, y + 8}, ink, cv::FILLED);
  if (c == 1) cv::rectangle(img, {x - 6, y - 8}, {x + 6, y + 8}, ink, cv::FILLED);
  if (c == 2) cv::circle(img, {x, y}, 7, ink, cv::FILLED);
  img += n;
  return img;
}

// A fake library index with the three class ids, and classify/{train,val}/<id>/<scene>_<im>.png:
// scenes 0-3 train, scene 4 validation, 8 images per class and scene.
void write_set(const fs::path& dir) {
  nlohmann::json index = {{"format_version", 1}, {"tools", nlohmann::json::array()}};
  for (const auto& c : kClasses) index["tools"].push_back({{"folder", c}, {"id", c}});
  fs::create_directories(dir / "lib");
  write_file_atomic(dir / "lib/library.json", index.dump(2));
  std::mt19937 rng(5);
  for (int scene = 0; scene < 5; ++scene) {
    const fs::path split = dir / "set/classify" / (scene < 4 ? "train" : "val");
    for (int im = 0; im < 24; ++im) {
      const int c = im % 3;
      fs::create_directories(split / kClasses[c]);
      char name[32];
      std::snprintf(name, sizeof name, "%06d_%06d.png", scene, im);
      cv::imwrite((split / kClasses[c] / name).string(), synthetic_image(c, rng));
    }
  }
}

// Trained once per process: 6 epochs at 32 px, an 8-channel small_resnet (about 80 k parameters).
struct TinyModel {
  fs::path dir, model;
  std::string log;
  int exit_code = -1;
};
const TinyModel& tiny_model() {
  static const TinyModel m = [] {
    TinyModel t;
    t.dir = test::scratch_dir("classifier_tiny");
    write_set(t.dir);
    t.model = t.dir / "model";
    const auto r = test::run_command(std::string(kPython) + " " + script().string() + " train --data " +
                                     (t.dir / "set").string() + " --library " + (t.dir / "lib").string() + " --out " +
                                     t.model.string() + " --epochs 8 --size 32 --width 8 --batch 16 --lr 0.01 --threads 1 --seed 3 2>&1");
    t.log = r.output;
    t.exit_code = r.exit_code;
    return t;
  }();
  return m;
}

#define REQUIRE_TORCH() \
  if (!torch_available()) GTEST_SKIP() << kPython << " cannot import torch and torchvision (install python3-torch python3-torchvision)"

TEST(ClassifierTraining, TinyRunReachesWellAboveChance) {
  REQUIRE_TORCH();
  const TinyModel& m = tiny_model();
  ASSERT_EQ(m.exit_code, 0) << m.log;
  for (const char* f : {"model.onnx", "model.pt", "labels.txt", "classifier.json", "train_log.jsonl", "confusion.png",
                        "per_class_accuracy.json"})
    EXPECT_TRUE(fs::is_regular_file(m.model / f)) << f;
  const auto report = nlohmann::json::parse(read_file(m.model / "per_class_accuracy.json"));
  EXPECT_EQ(report["evaluated_on"], "validation");
  EXPECT_EQ(report["train_images"], 96);
  EXPECT_EQ(report["val_images"], 24);
  // Chance is 1/3 on the 24 held-out images (scene 4, never trained on).
  const double top1 = report["top1"].get<double>();
  std::printf("tiny run: validation top-1 %.3f (chance 0.333), %s s\n", top1, report["training_seconds"].dump().c_str());
  EXPECT_GE(top1, 0.75) << m.log;
  EXPECT_EQ(read_file(m.model / "labels.txt"), "bar_thin\nbar_wide\ndisc\n");
  const cv::Mat png = cv::imread((m.model / "confusion.png").string());
  EXPECT_GT(png.cols, 100);
}

TEST(ClassifierRuntime, OpenCvDnnGivesPyTorchsProbabilitiesWithin1e4) {
  REQUIRE_TORCH();
  const TinyModel& m = tiny_model();
  ASSERT_EQ(m.exit_code, 0) << m.log;
  const track::ToolClassifier classifier = track::ToolClassifier::load(m.model);
  ASSERT_EQ(classifier.labels(), kClasses);
  EXPECT_EQ(classifier.input_size(), 32);

  // The held-out images at the network size, and two that go through the centre crop and an
  // exact 2x area resize (64x64, and 80x64 whose centre 64x64 is used).
  std::vector<fs::path> images;
  for (const auto& c : kClasses)
    for (const auto& f : fs::directory_iterator(m.dir / "set/classify/val" / c)) images.push_back(f.path());
  std::sort(images.begin(), images.end());
  std::mt19937 rng(9);
  cv::Mat big;
  cv::resize(synthetic_image(2, rng), big, {64, 64}, 0, 0, cv::INTER_NEAREST);
  cv::imwrite((m.dir / "big.png").string(), big);
  cv::Mat wide(64, 80, CV_8UC3, cv::Scalar(200, 30, 30));
  big.copyTo(wide(cv::Rect(8, 0, 64, 64)));
  cv::imwrite((m.dir / "wide.png").string(), wide);
  images.push_back(m.dir / "big.png");
  images.push_back(m.dir / "wide.png");

  std::string command = std::string(kPython) + " " + script().string() + " predict --model " + m.model.string();
  for (const auto& p : images) command += " " + p.string();
  const auto r = test::run_command(command + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::istringstream lines(r.output);
  double worst = 0.0;
  int compared = 0;
  for (std::string line; std::getline(lines, line);) {
    const auto j = nlohmann::json::parse(line);
    const cv::Mat bgr = cv::imread(j["image"].get<std::string>(), cv::IMREAD_COLOR);
    const std::vector<double> ours = classifier.probabilities(bgr);
    const auto theirs = j["probabilities"].get<std::vector<double>>();
    ASSERT_EQ(ours.size(), theirs.size());
    double sum = 0.0;
    for (std::size_t k = 0; k < ours.size(); ++k) {
      worst = std::max(worst, std::abs(ours[k] - theirs[k]));
      sum += ours[k];
    }
    EXPECT_NEAR(sum, 1.0, 1e-5);
    ++compared;
  }
  std::printf("runtime vs PyTorch: %d images, largest probability difference %.2e\n", compared, worst);
  EXPECT_EQ(compared, static_cast<int>(images.size()));
  EXPECT_LT(worst, 1e-4);

  const auto ranked = classifier.rank(cv::imread(images.front().string()));
  ASSERT_EQ(ranked.size(), 3u);
  EXPECT_GE(ranked[0].probability, ranked[1].probability);
  EXPECT_GE(ranked[1].probability, ranked[2].probability);
}

// A camera frame is cut to the render recipe's crop (classifier.json "crop": frame and region),
// by the runtime and by the training program's reference alike; a render, which is that crop
// already, is taken whole. And flip_average averages the image with its mirror.
TEST(ClassifierRuntime, AFrameIsCutToTheRecipesCropAsTheReferenceCutsIt) {
  REQUIRE_TORCH();
  const TinyModel& m = tiny_model();
  ASSERT_EQ(m.exit_code, 0) << m.log;
  const fs::path model = m.dir / "model_cropped";
  fs::create_directories(model);
  for (const auto& f : fs::directory_iterator(m.model)) fs::copy_file(f.path(), model / f.path().filename(), fs::copy_options::overwrite_existing);
  auto meta = nlohmann::json::parse(read_file(model / "classifier.json"));
  meta["crop"] = {{"frame", {96, 64}}, {"region", {30, 0, 64, 64}}};
  write_file_atomic(model / "classifier.json", meta.dump(2));
  const track::ToolClassifier classifier = track::ToolClassifier::load(model);

  // The 64x64 region of a 96x64 frame, off its centre (whose square would start at x = 16).
  std::mt19937 rng(11);
  cv::Mat region;
  cv::resize(synthetic_image(0, rng), region, {64, 64}, 0, 0, cv::INTER_NEAREST);
  cv::Mat frame(64, 96, CV_8UC3);
  cv::randu(frame, cv::Scalar::all(0), cv::Scalar::all(255));
  region.copyTo(frame(cv::Rect(30, 0, 64, 64)));
  cv::imwrite((m.dir / "frame.png").string(), frame);
  cv::imwrite((m.dir / "region.png").string(), region);

  // The same frame at twice the resolution (the camera's aspect): the region scales with it.
  cv::Mat frame2x;
  cv::resize(frame, frame2x, {192, 128}, 0, 0, cv::INTER_NEAREST);
  cv::imwrite((m.dir / "frame2x.png").string(), frame2x);

  const std::vector<double> from_frame = classifier.probabilities(frame), from_region = classifier.probabilities(region);
  const std::vector<double> from_2x = classifier.probabilities(frame2x);
  double same = 0.0, same_2x = 0.0;
  for (std::size_t k = 0; k < from_frame.size(); ++k) {
    same = std::max(same, std::abs(from_frame[k] - from_region[k]));
    same_2x = std::max(same_2x, std::abs(from_2x[k] - from_region[k]));
  }
  EXPECT_LT(same, 1e-6) << "the frame's crop is its region";
  EXPECT_LT(same_2x, 1e-4) << "the 2x frame's crop is its region at 2x";

  const auto r = test::run_command(std::string(kPython) + " " + script().string() + " predict --model " + model.string() + " " +
                                   (m.dir / "frame.png").string() + " " + (m.dir / "region.png").string() + " " +
                                   (m.dir / "frame2x.png").string() + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::istringstream lines(r.output);
  double worst = 0.0;
  int compared = 0;
  for (std::string line; std::getline(lines, line); ++compared) {
    const auto theirs = nlohmann::json::parse(line)["probabilities"].get<std::vector<double>>();
    ASSERT_EQ(theirs.size(), from_frame.size());
    for (std::size_t k = 0; k < theirs.size(); ++k) worst = std::max(worst, std::abs(from_frame[k] - theirs[k]));
  }
  EXPECT_EQ(compared, 3);
  EXPECT_LT(worst, 1e-4) << "runtime vs PyTorch on the cropped frame, its region and the 2x frame";

  // flip_average (written by `ttool train`): the mean of the image's and its mirror's probabilities.
  ASSERT_TRUE(meta.value("flip_average", false));
  meta["flip_average"] = false;
  write_file_atomic(model / "classifier.json", meta.dump(2));
  const track::ToolClassifier single = track::ToolClassifier::load(model);
  cv::Mat mirrored;
  cv::flip(region, mirrored, 1);
  const std::vector<double> plain = single.probabilities(region), of_mirror = single.probabilities(mirrored);
  double averaged = 0.0, changed = 0.0;
  for (std::size_t k = 0; k < plain.size(); ++k) {
    averaged = std::max(averaged, std::abs(from_region[k] - 0.5 * (plain[k] + of_mirror[k])));
    changed = std::max(changed, std::abs(from_region[k] - plain[k]));
  }
  EXPECT_LT(averaged, 1e-6) << "flip_average is the mean over the image and its mirror";
  EXPECT_GT(changed, 1e-6) << "the mirror's probabilities differ, so the test can tell";
  meta["flip_average"] = 1;
  write_file_atomic(model / "classifier.json", meta.dump(2));
  EXPECT_THROW(track::ToolClassifier::load(model), Error) << "flip_average must be a boolean";
  meta["flip_average"] = true;

  meta["crop"] = {{"frame", {96, 64}}, {"region", {40, 0, 64, 64}}};  // beyond the frame's right edge
  write_file_atomic(model / "classifier.json", meta.dump(2));
  try {
    track::ToolClassifier::load(model);
    FAIL() << "a crop outside its frame loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'crop'"), std::string::npos) << e.what();
  }
}

TEST(ClassifierRuntime, LoadNamesTheMissingOrWrongFile) {
  const auto dir = test::scratch_dir("classifier_errors");
  try {
    track::ToolClassifier::load(dir);
    FAIL() << "an empty folder loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("model.onnx"), std::string::npos) << e.what();
  }
  write_file_atomic(dir / "model.onnx", "not a network");
  write_file_atomic(dir / "classifier.json", "{\"format_version\": 2}");
  try {
    track::ToolClassifier::load(dir / "model.onnx");
    FAIL() << "a future format loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("classifier.json"), std::string::npos) << e.what();
  }
  write_file_atomic(dir / "classifier.json",
                    R"({"format_version": 1, "input_size": 32, "channel_order": "RGB", "crop": "centre_square",
                        "resize": "area", "mean": [0.5, 0.5, 0.5], "std": [0.2, 0.2, 0.2], "output": "softmax"})");
  write_file_atomic(dir / "labels.txt", "only_one\n");
  try {
    track::ToolClassifier::load(dir);
    FAIL() << "one label loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("labels.txt"), std::string::npos) << e.what();
  }
  write_file_atomic(dir / "labels.txt", "a\nb\n");
  try {
    track::ToolClassifier::load(dir);
    FAIL() << "a broken ONNX file loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("model.onnx"), std::string::npos) << e.what();
  }
}

}  // namespace
