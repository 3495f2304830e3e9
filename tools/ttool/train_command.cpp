// `ttool train`: trains the tool classifier on a `ttool render` ImageFolder set with Debian's
// PyTorch (recipes/train/train_classifier.py) and checks what it wrote (docs/classifier.md).
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "commands.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"
#include "ttool/core/library.hpp"
#include "ttool/track/classifier.hpp"

extern char** environ;

namespace ttool::cli {

namespace {

namespace fs = std::filesystem;

struct TrainOptions {
  std::string data;
  std::string library;
  std::string out;
  int epochs = 20;
  int size = 96;
  int seed = 1;
  int threads = 2;
  int width = 16;
  std::string weights;
  std::string arch = "small_resnet";
  double zoom = 1.0;   // the augmentation's largest zoom (none: the mount fixes the head's image size)
  double shift = 0.0;  // ... and largest shift, a fraction of the half side (none: and its place)
  std::string frame;   // the camera's frame size WxH and the render recipe's output.crop X,Y,W,H,
  std::string crop;    // for classifier.json: the runtime cuts full frames to that square
};

bool is_image(const fs::path& p) {
  const std::string ext = p.extension().string();
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png";
}

fs::path classify_root(const fs::path& data) {
  for (const fs::path& candidate : {data / "classify", data})
    if (fs::is_directory(candidate / "train")) return candidate;
  throw Error("--data " + data.string() +
              " has no classify/train/ folder; give the OUT folder of `ttool render` with a classifier recipe.");
}

// The same checks as the training program, before Python and PyTorch take seconds to start.
void check_training_set(const fs::path& root, const ToolLibrary& library) {
  const fs::path train = root / "train";
  std::set<std::string> classes;
  for (const auto& entry : fs::directory_iterator(train))
    if (entry.is_directory()) classes.insert(entry.path().filename().string());
  if (classes.size() < 2)
    throw Error(train.string() + " has " + std::to_string(classes.size()) +
                " class folder(s); a classifier needs at least 2 tools, so render more tools.");
  for (const std::string& c : classes) {
    if (!library.contains(c))
      throw Error((train / c).string() + " is not a tool of --library " + library.root().string() +
                  "; render the set from this library or give the library it came from.");
    bool any = false;
    for (const auto& f : fs::directory_iterator(train / c)) any = any || (f.is_regular_file() && is_image(f.path()));
    if (!any) throw Error((train / c).string() + " has no images; render more images or delete the empty folder.");
  }
}

fs::path training_script() {
  if (const char* env = std::getenv("TTOOL_TRAIN_SCRIPT"); env && *env) return env;
  return fs::path(TTOOL_RECIPES_DIR) / "train" / "train_classifier.py";
}

std::string python_interpreter() {
  // Debian's python3-torch lives in /usr/bin/python3; a pyenv python3 on PATH has no torch.
  if (const char* env = std::getenv("TTOOL_PYTHON"); env && *env) return env;
  return "/usr/bin/python3";
}

int run_and_wait(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0)
    throw Error("cannot start " + args[0] + "; install python3-torch or set TTOOL_PYTHON to a Python with torch.");
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw Error("lost the training process " + args[0] + "; run `ttool train` again.");
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

int run_train(const TrainOptions& o) {
  const ToolLibrary library = ToolLibrary::open(o.library);
  check_training_set(classify_root(o.data), library);
  if (o.epochs < 1) throw Error("--epochs " + std::to_string(o.epochs) + " is below 1; give at least one epoch.");
  if (o.size < 32 || o.size > 512)
    throw Error("--size " + std::to_string(o.size) + " is outside 32..512; give the network input side in pixels, e.g. 96.");
  if (o.width < 4 || o.width > 256)
    throw Error("--width " + std::to_string(o.width) + " is outside 4..256; give small_resnet's first-stage channels, e.g. 16.");
  // fmt's "{}" is the shortest text that reads back as the same double: the script gets exactly
  // what was given, and a message shows 0.1 as 0.1.
  if (!(o.zoom >= 1.0 && o.zoom <= 2.0))  // written so that NaN is refused too
    throw Error("--zoom " + fmt::format("{}", o.zoom) + " is outside 1..2; give the augmentation's largest zoom, e.g. 1.1 (1: none).");
  if (!(o.shift >= 0.0 && o.shift <= 0.5))
    throw Error("--shift " + fmt::format("{}", o.shift) + " is outside 0..0.5; give the augmentation's largest shift, e.g. 0.06 (0: none).");
  if (o.frame.empty() != o.crop.empty())
    throw Error("--frame and --crop go together: give the camera's frame size and the render recipe's output.crop, "
                "e.g. --frame 1280x720 --crop 400,240,480,480.");
  if (!o.weights.empty() && !fs::is_regular_file(o.weights))
    throw Error("--weights " + o.weights + " does not exist; give a PyTorch state_dict file (.pth) for --arch.");
  const fs::path script = training_script();
  if (!fs::is_regular_file(script))
    throw Error("the training program " + script.string() +
                " does not exist; set TTOOL_TRAIN_SCRIPT to recipes/train/train_classifier.py of the ttool sources.");

  std::vector<std::string> args = {python_interpreter(), script.string(), "train", "--data", o.data, "--library",
                                   o.library, "--out", o.out, "--epochs", std::to_string(o.epochs), "--size",
                                   std::to_string(o.size), "--seed", std::to_string(o.seed), "--threads",
                                   std::to_string(o.threads), "--arch", o.arch, "--width", std::to_string(o.width),
                                   "--zoom", fmt::format("{}", o.zoom), "--shift", fmt::format("{}", o.shift)};
  if (!o.weights.empty()) args.insert(args.end(), {"--weights", o.weights});
  if (!o.crop.empty()) args.insert(args.end(), {"--frame", o.frame, "--crop", o.crop});
  std::fflush(stdout);
  const int code = run_and_wait(args);
  if (code != 0)
    throw Error("the training program " + script.string() + " stopped with exit code " + std::to_string(code) +
                "; fix what it printed above and run `ttool train` again.");

  // What the runtime needs must be there and load, so a broken export fails here, not mid-track.
  for (const char* name : {"model.onnx", "labels.txt", "classifier.json", "train_log.jsonl", "confusion.png", "per_class_accuracy.json"})
    if (!fs::is_regular_file(fs::path(o.out) / name))
      throw Error("the training program did not write " + (fs::path(o.out) / name).string() + "; run `ttool train` again.");
  const track::ToolClassifier classifier = track::ToolClassifier::load(o.out);
  const nlohmann::json report = nlohmann::json::parse(read_file(fs::path(o.out) / "per_class_accuracy.json"));
  std::printf("trained %zu tools; %s top-1 %.1f%%, top-3 %.1f%% on %d images; %.0f s; model in %s\n",
              classifier.labels().size(), report.at("evaluated_on").get<std::string>().c_str(),
              100.0 * report.at("top1").get<double>(), 100.0 * report.at("top3").get<double>(),
              report.at("images").get<int>(), report.at("training_seconds").get<double>(), o.out.c_str());
  return 0;
}

}  // namespace

void register_train(CLI::App& app) {
  auto options = std::make_shared<TrainOptions>();
  CLI::App* cmd = app.add_subcommand("train", "Train the tool classifier on a rendered ImageFolder set (PyTorch, CPU)");
  cmd->add_option("--data", options->data, "OUT of `ttool render` with a classifier recipe (its classify/ folder)")->required();
  cmd->add_option("--library", options->library, "The tool library the set was rendered from")->required();
  cmd->add_option("--out", options->out, "Model folder: model.onnx, labels.txt, classifier.json and the reports")->required();
  cmd->add_option("--epochs", options->epochs, "Passes over the training images")->capture_default_str();
  cmd->add_option("--size", options->size, "Network input side, px")->capture_default_str();
  cmd->add_option("--seed", options->seed, "Seed of initialisation, shuffling and augmentation")->capture_default_str();
  cmd->add_option("--threads", options->threads, "CPU threads for PyTorch")->capture_default_str();
  cmd->add_option("--arch", options->arch, "small_resnet (default, sized for the CPU), resnet18, efficientnet_v2_s")->capture_default_str();
  cmd->add_option("--width", options->width, "small_resnet's first-stage channels (the network's size)")->capture_default_str();
  cmd->add_option("--zoom", options->zoom, "Largest zoom of the augmentation (1: none; the mount fixes the head's image size)")
      ->capture_default_str();
  cmd->add_option("--shift", options->shift, "Largest shift of the augmentation, a fraction of the half side (0: none)")
      ->capture_default_str();
  cmd->add_option("--frame", options->frame, "The camera's frame size WxH, with --crop (e.g. 1280x720)");
  cmd->add_option("--crop", options->crop,
                  "The render recipe's output.crop X,Y,W,H: the runtime cuts frames of --frame size to it (default: the centre square)");
  cmd->add_option("--weights", options->weights, "PyTorch state_dict for transfer learning (e.g. ImageNet weights of --arch)");
  on_run(cmd, [options] { return run_train(*options); });
}

}  // namespace ttool::cli
