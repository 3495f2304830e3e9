// `ttool demo`: runs every stage built so far on the built-in default, by invoking the same
// subcommands a user would type, and prints each command line so the demo doubles as a tutorial.
// It grows as stages land.
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "ttool/core/error.hpp"
#include "ttool/core/library.hpp"

namespace ttool::cli {

namespace {

namespace fs = std::filesystem;

std::string self_executable() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("cannot find the ttool executable through /proc/self/exe: run the demo on Linux.");
  return self.string();
}

std::string quoted(const std::string& arg) {
  if (arg.find_first_of(" '\"$\\") == std::string::npos) return arg;
  std::string out = "'";
  for (char c : arg) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Runs `ttool args...` as a child process (no shell), echoing the command as a user would type it.
void run_step(const std::string& exe, const std::vector<std::string>& args) {
  std::string shown = "ttool";
  for (const auto& a : args) shown += " " + quoted(a);
  std::printf("\n$ %s\n", shown.c_str());
  std::fflush(stdout);
  const pid_t pid = ::fork();
  if (pid < 0) throw Error("cannot start `" + shown + "`: the system refused to fork.");
  if (pid == 0) {
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(exe.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    std::_Exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw Error(fmt::format("the demo step `{}` failed (exit {}); see its message above.", shown,
                            WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status)));
  }
}

}  // namespace

void register_demo(CLI::App& app) {
  CLI::App* demo = app.add_subcommand("demo", "Run every built stage on the built-in default (the TTool tool set)");
  struct Options {
    std::string out = "out/demo";
    std::string toolset = std::string(TTOOL_RECIPES_DIR) + "/toolsets/ttool-paper.yaml";
  };
  auto o = std::make_shared<Options>();
  demo->add_option("--out", o->out, "Folder for everything the demo writes")->capture_default_str();
  demo->add_option("--toolset", o->toolset, "Toolset recipe to build the library from")->capture_default_str();
  demo->footer(
      "Stages run so far: parametric catalogue -> library with tracker models -> validation -> previews -> TTool export -> board -> rendered training images.\n"
      "Scanning joins the demo as it is built.");
  on_run(demo, [o] {
    const auto start = std::chrono::steady_clock::now();
    const std::string exe = self_executable();
    const fs::path out = o->out;
    const std::string library = (out / "library").string();
    fs::create_directories(out / "previews");

    // Stage 1: the parametric catalogue, generated and QA-checked into a library, with each tool's
    // tracker model. 300-px views take about half the time of the default 600 px (contours within
    // 0.13 mm instead of 0.06 mm, docs/tracker.md), which keeps the demo near a minute.
    run_step(exe, {"library", "add-toolset", o->toolset, "--library", library, "--overwrite", "--tracker-image-size", "300"});
    run_step(exe, {"library", "list", "--library", library});
    run_step(exe, {"library", "validate", "--library", library});
    for (const std::string& id : ToolLibrary::open(library).ids()) {
      run_step(exe, {"library", "preview", id, "--library", library, "--out", (out / "previews" / (id + ".png")).string()});
    }
    // Stage 2: the same library as an existing TTool install reads it.
    run_step(exe, {"library", "export-ttool", "--library", library, "--out", (out / "ttool" / "config.yml").string()});
    // Stage 3: the marker board a toolset owner prints to scan a new bit (A4, ChArUco).
    run_step(exe, {"board", "--layout", "charuco", "--rows", "7", "--cols", "5", "--square", "36", "--marker", "27",
                   "--out", (out / "board").string()});
    // Stage 4: a few classifier training images of the library's tools through TTool's camera.
    run_step(exe, {"render", "--recipe", std::string(TTOOL_RECIPES_DIR) + "/render/classifier.yaml", "--library", library,
                   "--out", (out / "render" / "classifier").string(), "--count", "4", "--seed", "1"});

    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf(
        "\ndemo finished in %.1f s. Look at:\n  %s/library/        the tool library (library.json, <id>/model.obj, tool.json, tracker_model.bin)\n"
        "  %s/previews/*.png  a picture of every tool\n  %s/ttool/config.yml the library as TTool's config\n"
        "  %s/board/          a printable ChArUco board (board.pdf at 100 %%) and its board.yaml\n"
        "  %s/render/classifier/mosaic.jpg  rendered training images (BOP, ImageFolder, COCO beside it)\n",
        seconds, out.c_str(), out.c_str(), out.c_str(), out.c_str(), out.c_str());
    return 0;
  });
}

}  // namespace ttool::cli
