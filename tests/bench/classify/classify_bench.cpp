// Classifier benchmark (issue 8). Renders a training set (train_set.yaml: 7 of the 10 HDR maps)
// and an evaluation set (eval_set.yaml: another seed, the other 3 maps, wider lighting) with
// `ttool render`, trains with `ttool train`, then measures on the evaluation set: top-1/top-3,
// the confusion matrix, inference ms per frame on one thread, and the size accuracy inside the
// typologies with two sizes, classifier alone against classifier plus the contour fit. Ends with
// the prediction on the real onboard frame. Every stage is cached (--resume, an existing model).
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>

#include "bench_machine.hpp"
#include "tracker_setting.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/camera.hpp"
#include "ttool/core/camera_io.hpp"
#include "ttool/core/error.hpp"
#include "ttool/core/library.hpp"
#include "ttool/track/classifier.hpp"
#include "ttool/track/size_settling.hpp"

namespace {

namespace fs = std::filesystem;
using namespace ttool;

// The side the bench's recipes render at; sets at another side are derived from them.
constexpr int kRecipeSide = 96;

struct Options {
  std::string library;
  // The defaults are the measured set-up of docs/benchmarks.md (Classifier, session 19).
  int train_count = 22000;
  int eval_count = 1100;
  int epochs = 20;
  int size = 160;
  int render_side = 160;  // the training and evaluation renders' side
  // X,Y,W,H of the 1280x720 frame the sets are rendered from ("recipe": the recipes' centre square).
  std::string crop = "400,240,480,480";
  int width = 16;  // small_resnet's first-stage channels
  std::string arch = "small_resnet";
  std::string zoom = "1", shift = "0";  // the training augmentation's largest zoom and shift
  int threads = 2;
  int refine_frames = 0;  // 0: every multi-size evaluation image
  int size_count = 200;   // full-frame renders of the multi-size tools (size_set.yaml)
  std::string fit_sets = "both";  // which sets the size fit runs on: eval, full or both
  std::string fit_log;            // CSV of every refined candidate on the full frames
  track::SizeSettlingOptions fit;
  std::string real_data;
  std::string ttool = TTOOL_EXE;
};

void run(const std::string& command) {
  std::printf("$ %s\n", command.c_str());
  std::fflush(stdout);
  if (std::system(command.c_str()) != 0) throw Error("the command above failed; fix what it printed and run the benchmark again.");
}

// The 10 HDR maps of the real data, sorted: the first 7 light the training set, the last 3 the
// evaluation set, through folders of links the recipes name with ${TTOOL_CLS_HDRI_*}.
void split_hdri(const fs::path& real, const fs::path& cache) {
  std::vector<fs::path> maps;
  for (const auto& e : fs::directory_iterator(real / "hdri"))
    if (e.path().extension() == ".hdr" || e.path().extension() == ".exr") maps.push_back(e.path());
  std::sort(maps.begin(), maps.end());
  if (maps.size() < 4) throw Error((real / "hdri").string() + " has fewer than 4 HDR maps; the benchmark needs the real data's 10.");
  const std::size_t train = maps.size() * 7 / 10;
  for (const char* name : {"hdri_train", "hdri_eval"}) fs::create_directories(cache / name);
  for (std::size_t i = 0; i < maps.size(); ++i) {
    const fs::path link = cache / (i < train ? "hdri_train" : "hdri_eval") / maps[i].filename();
    if (!fs::exists(link)) fs::create_symlink(maps[i], link);
  }
  setenv("TTOOL_CLS_HDRI_TRAIN", (cache / "hdri_train").c_str(), 1);
  setenv("TTOOL_CLS_HDRI_EVAL", (cache / "hdri_eval").c_str(), 1);
  setenv("TTOOL_REAL_DATA", real.c_str(), 1);
}

// The name part of sets and models made from another crop (empty for the recipes' own).
std::string crop_suffix(const std::vector<int>& crop) {
  return crop.empty() ? "" : fmt::format("_c{}_{}_{}", crop[0], crop[1], crop[2]);
}

// The suffix of the cache folders of sets rendered at another side or from another crop.
std::string set_suffix(int side, const std::vector<int>& crop) {
  return (side == kRecipeSide ? "" : "_s" + std::to_string(side)) + crop_suffix(crop);
}

// X,Y,W,H -> four numbers, a square inside the 1280x720 frame; "recipe" gives none.
std::vector<int> parse_crop(const std::string& text) {
  if (text == "recipe") return {};
  std::vector<int> v;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, ',');) v.push_back(std::atoi(part.c_str()));
  if (v.size() != 4 || v[2] <= 0 || v[2] != v[3] || v[0] < 0 || v[1] < 0 || v[0] + v[2] > 1280 || v[1] + v[3] > 720)
    throw Error("--crop " + text + " is not a square X,Y,W,H inside the 1280x720 frame; give e.g. 400,240,480,480, or recipe.");
  return v;
}

// The recipe at another image side or crop, written into the cache. A larger network input needs
// larger renders: upscaled 96 px renders hold no more of the chain bar's head than before.
fs::path recipe_at_side(const fs::path& recipe, int side, const std::vector<int>& crop, const fs::path& cache) {
  if (side == kRecipeSide && crop.empty()) return recipe;
  YAML::Emitter out;
  try {
    YAML::Node node = YAML::LoadFile(recipe.string());
    node["output"]["size"] = std::vector<int>{side, side};
    if (!crop.empty()) node["output"]["crop"] = crop;
    out << node;
  } catch (const YAML::Exception& e) {
    throw Error(recipe.string() + " cannot be read as YAML (" + e.what() + "); restore it from the ttool sources.");
  }
  const fs::path copy = cache / (recipe.stem().string() + set_suffix(side, crop) + ".yaml");
  write_file_atomic(copy, std::string("# ") + recipe.string() + " at " + std::to_string(side) + "x" + std::to_string(side) +
                              (crop.empty() ? "" : fmt::format(" from the crop {},{},{},{}", crop[0], crop[1], crop[2], crop[3])) +
                              ", written by ttool_classify_bench\n" + out.c_str() + "\n");
  return copy;
}

// The cache folder of a rendered set: the recipes' own sets keep their old names.
fs::path set_folder(const fs::path& cache, const std::string& set, int side, const std::vector<int>& crop) {
  return cache / (set + set_suffix(side, crop));
}

struct Sample {
  fs::path image;
  std::string truth;
  double visible = -1.0;  // the renderer's visible fraction of the tool (scoring only); -1 unknown
};

// Where the wood hides the tool, one image may not show what tells two sizes or two bars apart,
// so the figures are also given by how much of the tool the renderer says is visible.
constexpr int kVisibilityBins = 3;
const char* const kVisibilityNames[kVisibilityBins] = {"in the air (visible >= 0.97)", "partly hidden (0.5-0.97)",
                                                        "mostly hidden (< 0.5)"};
int visibility_bin(double visible) { return visible >= 0.97 || visible < 0.0 ? 0 : (visible >= 0.5 ? 1 : 2); }

// The frame record `ttool render` wrote beside the image (records/SCENE/FRAME.json, docs/datasets.md).
double recorded_visible_fraction(const fs::path& set, const fs::path& image) {
  const std::string stem = image.stem().string();  // SCENE_FRAME
  const auto cut = stem.find('_');
  if (cut == std::string::npos) return -1.0;
  const fs::path record = set / "records" / stem.substr(0, cut) / (stem.substr(cut + 1) + ".json");
  if (!fs::exists(record)) return -1.0;
  const nlohmann::json j = nlohmann::json::parse(read_file(record));
  if (!j.contains("scene_gt_info") || j["scene_gt_info"].empty()) return -1.0;
  return j["scene_gt_info"][0].value("visib_fract", -1.0);
}

std::vector<Sample> eval_samples(const fs::path& set) {
  std::vector<Sample> out;
  for (const char* split : {"train", "val"}) {
    const fs::path dir = set / "classify" / split;
    if (!fs::is_directory(dir)) continue;
    for (const auto& c : fs::directory_iterator(dir))
      for (const auto& f : fs::directory_iterator(c.path()))
        out.push_back({f.path(), c.path().filename().string(), recorded_visible_fraction(set, f.path())});
  }
  std::sort(out.begin(), out.end(), [](const Sample& a, const Sample& b) { return a.image < b.image; });
  return out;
}

// The TTool camera as the classifier recipes render through it: the centre 720x720 or `crop`,
// resized (side 0: the full 1280x720 frame).
Camera classifier_camera(const fs::path& real, int side, const std::vector<int>& crop = {}) {
  const fs::path file = real / "ttool/calibration_orange_A_1280_720_r.yml";
  const Camera full = fs::exists(file) ? read_opencv_camera_yaml(file)
                                       : Camera::radial_tangential(1280, 720, 561.79718862595769, 561.46049053435411, 643.49424059711373,
                                                                   344.30617832682464,
                                                                   {-0.24776321654659408, 0.074589742789025762, 0.00020010415733276928,
                                                                    0.00023476155179987635, -0.010510058960990047});
  if (side <= 0) return full;
  return (crop.empty() ? full.cropped(280, 0, 720, 720) : full.cropped(crop[0], crop[1], crop[2], crop[3])).resized(side, side);
}

// The recipes' nominal mount (classifier.mount): the bit's chuck end at (0, 75, 25) mm in the
// camera frame, its axis pitched 13° up the image. This is the initial pose a user sets once for
// the power tool; the per-image jitter and spin of the renderer are not known to it.
Pose nominal_mount_pose() {
  const double pitch = 13.0 * M_PI / 180.0;
  const Eigen::Vector3d z(0.0, -std::sin(pitch), std::cos(pitch));
  const Eigen::Vector3d x = Eigen::Vector3d::UnitY().cross(z).normalized();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return make_pose(R, Eigen::Vector3d(0.0, 75.0, 25.0), "the nominal mount");
}

void print_confusion(const std::vector<std::string>& labels, const std::map<std::string, std::map<std::string, int>>& confusion) {
  std::printf("confusion (rows: truth, columns: prediction, in labels.txt order)\n");
  for (std::size_t r = 0; r < labels.size(); ++r) {
    std::printf("  %2zu %-32s", r + 1, labels[r].c_str());
    for (const auto& c : labels) {
      const auto row = confusion.find(labels[r]);
      const int n = row == confusion.end() || !row->second.count(c) ? 0 : row->second.at(c);
      std::printf(" %4d", n);
    }
    std::printf("\n");
  }
}

struct SizeTally {
  int considered = 0;      // images of a multi-size tool
  int typology_right = 0;  // ... whose top entry has the right typology: the size is decided among these
  int alone_right = 0;
  int fit_right = 0;
  int refined = 0;
  double fit_ms = 0.0;
  // The same counts by visibility_bin().
  int bin_typology_right[kVisibilityBins] = {}, bin_alone_right[kVisibilityBins] = {}, bin_fit_right[kVisibilityBins] = {};
};

// Settles the size of every image of a multi-size tool whose top entry has the right typology.
// `side` > 0: the image is resized to side x side for the fit (and `camera` must match it).
SizeTally tally_sizes(const std::vector<Sample>& samples, const std::vector<std::vector<track::RankedTool>>& rankings,
                      const ToolLibrary& library, const std::set<std::string>& multi, const Camera& camera, int side,
                      int limit, const track::SizeSettlingOptions& fit, std::FILE* log) {
  SizeTally t;
  const Pose initial = nominal_mount_pose();
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!multi.count(samples[i].truth)) continue;
    if (limit > 0 && t.considered >= limit) break;
    ++t.considered;
    if (library.get(rankings[i][0].tool_id).typology != library.get(samples[i].truth).typology) continue;
    ++t.typology_right;
    const int bin = visibility_bin(samples[i].visible);
    ++t.bin_typology_right[bin];
    t.alone_right += rankings[i][0].tool_id == samples[i].truth;
    t.bin_alone_right[bin] += rankings[i][0].tool_id == samples[i].truth;
    cv::Mat image = cv::imread(samples[i].image.string(), cv::IMREAD_COLOR);
    if (side > 0) cv::resize(image, image, cv::Size(side, side), 0, 0, cv::INTER_LINEAR);
    const auto t0 = std::chrono::steady_clock::now();
    const track::SettledRanking s = track::settle_size(rankings[i], library, camera, initial, image, fit);
    t.fit_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    t.refined += !s.candidates.empty();
    for (const auto& c : s.candidates) {
      if (log == nullptr) break;
      const Eigen::Vector3d moved = c.pose.translation() - initial.translation();
      const double turned = Eigen::AngleAxisd(c.pose.linear() * initial.linear().transpose()).angle() * 180.0 / M_PI;
      std::fprintf(log, "%s,%s,%s,%.5f,%.5f,%.3f,%.3f,%.3f,%.3f\n", samples[i].image.filename().c_str(), samples[i].truth.c_str(),
                   c.tool_id.c_str(), c.probability, c.fit_score, moved.x(), moved.y(), moved.z(), turned);
    }
    t.fit_right += s.with_fit.front().tool_id == samples[i].truth;
    t.bin_fit_right[bin] += s.with_fit.front().tool_id == samples[i].truth;
  }
  return t;
}

void print_size_tally(const std::string& set, const SizeTally& t) {
  std::printf("size inside the typology, %s: %d images of multi-size tools, %d with the right typology first, %d refined\n",
              set.c_str(), t.considered, t.typology_right, t.refined);
  if (t.typology_right > 0)
    std::printf("  classifier alone %.2f%% (%d), classifier plus fit %.2f%% (%d); fit %.0f ms per refined image\n",
                100.0 * t.alone_right / t.typology_right, t.alone_right, 100.0 * t.fit_right / t.typology_right, t.fit_right,
                t.refined ? t.fit_ms / t.refined : 0.0);
  for (int b = 0; b < kVisibilityBins; ++b)
    if (t.bin_typology_right[b] > 0)
      std::printf("    %-30s %3d images: alone %.2f%% (%d), plus fit %.2f%% (%d)\n", kVisibilityNames[b], t.bin_typology_right[b],
                  100.0 * t.bin_alone_right[b] / t.bin_typology_right[b], t.bin_alone_right[b],
                  100.0 * t.bin_fit_right[b] / t.bin_typology_right[b], t.bin_fit_right[b]);
}

// The first 8 hex digits of the recipe hash in the set's recipe.stamp (docs/formats/dataset.md).
std::string training_recipe_tag(const fs::path& set) {
  const fs::path stamp = set / "recipe.stamp";
  if (!fs::is_regular_file(stamp)) throw Error(stamp.string() + " is missing; render the training set again with this ttool.");
  std::istringstream in(read_file(stamp));
  std::string key, sha;
  in >> key >> sha;
  if (key != "recipe_sha256" || sha.size() < 8) throw Error(stamp.string() + " is not a recipe stamp; delete " + set.string() + " and run again.");
  return sha.substr(0, 8);
}

int run_benchmark(const Options& o) {
  std::printf("machine: %s\n", bench::machine_description().c_str());
  const fs::path real = o.real_data.empty() ? fs::path(TTOOL_SOURCE_DIR) / "../shared/data" : fs::path(o.real_data);
  if (!fs::is_directory(real / "hdri")) throw Error("--real-data " + real.string() + " has no hdri/; give the shared real data folder.");
  const fs::path cache = TTOOL_BENCH_CACHE;
  fs::create_directories(cache);
  split_hdri(real, cache);
  const std::string exe = o.ttool;
  const std::string bench_dir = std::string(TTOOL_SOURCE_DIR) + "/tests/bench/classify/";

  // 1. Render (resumable).
  const auto t_render = std::chrono::steady_clock::now();
  const std::vector<int> crop = parse_crop(o.crop);
  const fs::path train_set = set_folder(cache, "train", o.render_side, crop), eval_set = set_folder(cache, "eval", o.render_side, crop);
  run(exe + " render --recipe " + recipe_at_side(bench_dir + "train_set.yaml", o.render_side, crop, cache).string() + " --library " +
      o.library + " --out " + train_set.string() + " --count " + std::to_string(o.train_count) + " --threads " +
      std::to_string(o.threads) + " --resume");
  run(exe + " render --recipe " + recipe_at_side(bench_dir + "eval_set.yaml", o.render_side, crop, cache).string() + " --library " +
      o.library + " --out " + eval_set.string() + " --count " + std::to_string(o.eval_count) + " --threads " +
      std::to_string(o.threads) + " --resume");
  std::printf("render (this run, cached frames skipped): %.0f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t_render).count());

  // 2. Train (kept when the model of this count, epoch number and training recipe exists: the
  // training set's stamp is in the name, so a changed recipe never reuses an old model).
  const fs::path model = cache / ("model_" + training_recipe_tag(train_set) + "_" + std::to_string(o.train_count) + "_e" + std::to_string(o.epochs) + "_s" +
                                  std::to_string(o.size) + (o.width == 16 ? "" : "_w" + std::to_string(o.width)) +
                                  (o.render_side == kRecipeSide ? "" : "_r" + std::to_string(o.render_side)) +
                                  crop_suffix(crop) +
                                  "_z" + o.zoom + "_t" + o.shift +
                                  (o.arch == "small_resnet" ? "" : "_" + o.arch));
  if (!fs::is_regular_file(model / "model.onnx"))
    run(exe + " train --data " + train_set.string() + " --library " + o.library + " --out " + model.string() +
        " --epochs " + std::to_string(o.epochs) + " --size " + std::to_string(o.size) + " --width " + std::to_string(o.width) +
        " --zoom " + o.zoom + " --shift " + o.shift + " --arch " + o.arch + " --threads " + std::to_string(o.threads) +
        (crop.empty() ? "" : " --frame 1280x720 --crop " + o.crop));
  const nlohmann::json report = nlohmann::json::parse(read_file(model / "per_class_accuracy.json"));
  std::printf("training: %d images (%d validation, split by scene), %d epochs, %.0f s; validation top-1 %.2f%%\n",
              report["train_images"].get<int>(), report["val_images"].get<int>(), o.epochs,
              report["training_seconds"].get<double>(), 100.0 * report["top1"].get<double>());

  // 3. The evaluation set through the C++ runtime, on one thread.
  cv::setNumThreads(1);
  const track::ToolClassifier classifier = track::ToolClassifier::load(model);
  const ToolLibrary library = ToolLibrary::open(o.library);
  const std::vector<Sample> samples = eval_samples(eval_set);
  if (samples.empty()) throw Error(eval_set.string() + " has no classify/ images; render the evaluation set again.");
  std::map<std::string, std::map<std::string, int>> confusion;
  std::vector<std::vector<track::RankedTool>> rankings;
  int top1 = 0, top3 = 0;
  int bin_images[kVisibilityBins] = {}, bin_top1[kVisibilityBins] = {};
  double ms = 0.0;
  for (const Sample& s : samples) {
    const cv::Mat bgr = cv::imread(s.image.string(), cv::IMREAD_COLOR);
    const auto t0 = std::chrono::steady_clock::now();
    auto ranked = classifier.rank(bgr);
    ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    top1 += ranked[0].tool_id == s.truth;
    ++bin_images[visibility_bin(s.visible)];
    bin_top1[visibility_bin(s.visible)] += ranked[0].tool_id == s.truth;
    for (int k = 0; k < 3 && k < static_cast<int>(ranked.size()); ++k) top3 += ranked[k].tool_id == s.truth;
    ++confusion[s.truth][ranked[0].tool_id];
    rankings.push_back(std::move(ranked));
  }
  const double n = static_cast<double>(samples.size());
  std::printf("evaluation set: %zu images; top-1 %.2f%%, top-3 %.2f%%; inference %.2f ms per frame (one thread, %dx%d, preprocessing included)\n",
              samples.size(), 100.0 * top1 / n, 100.0 * top3 / n, ms / n, classifier.input_size(), classifier.input_size());
  for (int b = 0; b < kVisibilityBins; ++b)
    if (bin_images[b] > 0)
      std::printf("  %-30s %4d images: top-1 %.2f%%\n", kVisibilityNames[b], bin_images[b], 100.0 * bin_top1[b] / bin_images[b]);
  print_confusion(classifier.labels(), confusion);

  // 4. Size inside the typologies with two or more sizes: classifier alone vs plus the fit.
  std::map<std::string, int> typology_sizes;
  for (const auto& e : library.list()) ++typology_sizes[e.typology];
  std::set<std::string> multi;
  for (const auto& e : library.list())
    if (typology_sizes[e.typology] > 1) multi.insert(e.id);
  for (const std::string& id : multi)
    if (!fs::exists(library.tool_dir(id) / "tracker_model.bin"))
      run(exe + " library prepare-tracker " + id + " --library " + o.library);
  // (a) The evaluation images (96x96 unless --render-side). The tracker runs on the image upscaled to 384x384 (the
  // paper's classifier input) through the matching camera: its segment lengths are in pixels and
  // were tuned for frames of that scale.
  if (o.fit_sets != "full")
    print_size_tally("the " + std::to_string(o.render_side) + "x" + std::to_string(o.render_side) +
                         " evaluation set, upscaled to 384x384 for the fit",
                     tally_sizes(samples, rankings, library, multi, classifier_camera(real, 384, crop), 384, o.refine_frames, o.fit, nullptr));
  // (b) Full 1280x720 frames of the multi-size tools, as `ttool track --classifier` sees them:
  // the classifier cuts them to its classifier.json crop itself, the fit runs on the whole frame.
  if (o.size_count > 0 && o.fit_sets != "eval") {
    std::FILE* fit_log = o.fit_log.empty() ? nullptr : std::fopen(o.fit_log.c_str(), "w");
    if (fit_log) std::fprintf(fit_log, "image,truth,candidate,probability,fit_score,moved_x_mm,moved_y_mm,moved_z_mm,turned_deg\n");
    run(exe + " render --recipe " + bench_dir + "size_set.yaml --library " + o.library + " --out " + (cache / "size").string() +
        " --count " + std::to_string(o.size_count) + " --threads " + std::to_string(o.threads) + " --resume");
    const std::vector<Sample> full = eval_samples(cache / "size");
    std::vector<std::vector<track::RankedTool>> full_rankings;
    for (const Sample& s : full) full_rankings.push_back(classifier.rank(cv::imread(s.image.string(), cv::IMREAD_COLOR)));
    print_size_tally("full 1280x720 frames (size_set.yaml)",
                     tally_sizes(full, full_rankings, library, multi, classifier_camera(real, 0), 0, o.refine_frames, o.fit, fit_log));
    if (fit_log) std::fclose(fit_log);
  }

  // 5. The real onboard frame.
  const fs::path onboard = real / "ttool/onboard_frame_1280x720.png";
  if (fs::exists(onboard)) {
    const auto ranked = classifier.rank(cv::imread(onboard.string(), cv::IMREAD_COLOR));
    std::printf("real onboard frame %s:\n", onboard.c_str());
    for (int k = 0; k < 5 && k < static_cast<int>(ranked.size()); ++k)
      std::printf("  %d  %-36s %.4f\n", k + 1, ranked[k].tool_id.c_str(), ranked[k].probability);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Classifier benchmark (issue 8): render, train, evaluate, settle the size."};
  app.add_option("--library", o.library, "Library with the 11 catalogue tools (writable: tracker models are prepared in it)")->required();
  app.add_option("--train-count", o.train_count, "Training renders (tools take turns)")->capture_default_str();
  app.add_option("--eval-count", o.eval_count, "Evaluation renders")->capture_default_str();
  app.add_option("--epochs", o.epochs, "Training epochs")->capture_default_str();
  app.add_option("--size", o.size, "Network input side, px")->capture_default_str();
  app.add_option("--render-side", o.render_side, "Side of the training and evaluation renders, px (other than 96: own cache folders)")
      ->capture_default_str()
      ->check(CLI::Range(16, 1024));
  app.add_option("--crop", o.crop, "X,Y,W,H: render the sets from this square of the 1280x720 frame; recipe: the recipes' centre 280,0,720,720")
      ->capture_default_str();
  app.add_option("--width", o.width, "small_resnet's first-stage channels (16: 0.31 M parameters, 32: 1.2 M)")->capture_default_str();
  app.add_option("--arch", o.arch, "Network (ttool train --arch)")->capture_default_str();
  app.add_option("--zoom", o.zoom, "Training augmentation's largest zoom (ttool train --zoom)")->capture_default_str();
  app.add_option("--shift", o.shift, "Training augmentation's largest shift (ttool train --shift)")->capture_default_str();
  app.add_option("--threads", o.threads, "Render and training threads")->capture_default_str();
  app.add_option("--size-count", o.size_count, "Full 1280x720 renders of the multi-size tools for the size fit (0: none)")->capture_default_str();
  app.add_option("--refine-frames", o.refine_frames, "Refine at most this many evaluation images (0: all)")->capture_default_str();
  app.add_option("--ttool", o.ttool, "The ttool executable (default: this build's)")->capture_default_str();
  app.add_option("--real-data", o.real_data, "The shared real data (default: ../shared/data beside the repository)");
  app.add_option("--fit-sets", o.fit_sets, "Sets the size fit runs on: eval, full or both")->capture_default_str()->check(CLI::IsMember({"eval", "full", "both"}));
  app.add_option("--fit-passes", o.fit.refine_passes, "Refinement frames per candidate on the same image")->capture_default_str();
  app.add_option("--fit-min-probability", o.fit.min_probability, "Refine only same-typology candidates the classifier gives at least this")->capture_default_str();
  app.add_option("--fit-log", o.fit_log, "CSV of every refined candidate of the full frames (probability, fit, how far it moved)");
  std::vector<std::string> fit_settings;
  app.add_option("--fit-set", fit_settings, "Change a TrackerConfig field of the size fit, NAME=VALUE (repeatable)");
  CLI11_PARSE(app, argc, argv);
  try {
    for (const auto& setting : fit_settings) {
      bench::apply_tracker_setting(o.fit.tracker, setting, "--fit-set");
      std::printf("size fit: %s\n", setting.c_str());
    }
    std::printf("size fit: candidates with probability >= %.3f, %d refinement passes\n", o.fit.min_probability, o.fit.refine_passes);
    return run_benchmark(o);
  } catch (const ttool::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
