#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <vector>

#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"
#include "ttool/render/blender_export.hpp"

extern char** environ;

namespace ttool::render {
namespace {

double unix_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::vector<std::string> frame_names(const std::filesystem::path& job_json) {
  const nlohmann::json job = nlohmann::json::parse(read_file(job_json));
  std::vector<std::string> names;
  for (const auto& scene : job.at("scenes")) {
    for (const auto& frame : scene.at("frames")) names.push_back(frame.at("name").get<std::string>());
  }
  return names;
}

// Runs argv with stdout and stderr into `log`; returns the wait status.
int spawn_and_wait(const std::vector<std::string>& args, const std::filesystem::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw Error("cannot start " + args[0] + "; check that it is an executable Blender (set TTOOL_BLENDER).");
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw Error("lost the Blender process started from " + args[0] + "; run the job again.");
  }
  return status;
}

}  // namespace

std::filesystem::path cycles_script_path() {
  const char* env = std::getenv("TTOOL_CYCLES_SCRIPT");
  const std::filesystem::path path = env && *env ? std::filesystem::path(env) : std::filesystem::path(TTOOL_CYCLES_SCRIPT_DEFAULT);
  if (!std::filesystem::is_regular_file(path)) {
    throw Error("the Cycles script " + path.string() +
                " does not exist; set TTOOL_CYCLES_SCRIPT to render/blender/ttool_cycles.py of the ttool sources.");
  }
  return path;
}

std::filesystem::path find_blender() {
  if (const char* env = std::getenv("TTOOL_BLENDER"); env && *env) {
    if (access(env, X_OK) == 0) return env;
    throw Error(std::string("TTOOL_BLENDER is ") + env + ", which is not an executable; point it at Blender 3.4 or unset it.");
  }
  if (const char* path = std::getenv("PATH")) {
    std::string dirs = path;
    std::size_t start = 0;
    while (start <= dirs.size()) {
      const std::size_t end = std::min(dirs.find(':', start), dirs.size());
      const std::filesystem::path candidate = std::filesystem::path(dirs.substr(start, end - start)) / "blender";
      if (end > start && access(candidate.c_str(), X_OK) == 0) return candidate;
      start = end + 1;
    }
  }
  throw Error("Blender is not installed (no `blender` on PATH); install it with `sudo apt-get install blender` "
              "(Debian's 3.4) or set TTOOL_BLENDER to its executable.");
}

BlenderRunReport run_blender(const std::filesystem::path& job_json, const std::filesystem::path& out_dir) {
  BlenderRunReport report = run_blender_until_failure(job_json, out_dir);
  if (!report.failure.empty()) throw Error(report.failure);
  return report;
}

BlenderRunReport run_blender_until_failure(const std::filesystem::path& job_json, const std::filesystem::path& out_dir) {
  const std::filesystem::path blender = find_blender();
  const std::filesystem::path script = cycles_script_path();
  std::filesystem::create_directories(out_dir);
  BlenderRunReport report;
  report.log = out_dir / "blender.log";
  const std::filesystem::path timing_log = out_dir / "cycles_log.json";
  std::filesystem::remove(timing_log);
  const std::vector<std::string> args = {blender.string(), "-b", "--factory-startup", "--python-exit-code", "2",
                                         "-P", script.string(), "--", job_json.string(), out_dir.string()};
  const double launch = unix_seconds();
  const auto start = std::chrono::steady_clock::now();
  const int status = spawn_and_wait(args, report.log);
  report.process_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  nlohmann::json log;
  if (std::filesystem::exists(timing_log)) log = nlohmann::json::parse(read_file(timing_log));
  const auto names = frame_names(job_json);
  std::size_t finished = 0;
  if (log.contains("frames")) {
    for (const auto& f : log.at("frames")) {
      BlenderFrameResult r;
      r.name = f.at("name").get<std::string>();
      r.image = out_dir / (r.name + ".exr");
      r.render_seconds = f.at("end").get<double>() - f.at("start").get<double>();
      r.render_cpu_seconds = f.value("cpu_seconds", 0.0);
      report.frames.push_back(r);
      if (finished == 0) report.startup_seconds = f.at("start").get<double>() - launch;
      ++finished;
    }
  }
  if (log.contains("scenes")) {
    for (const auto& s : log.at("scenes")) {
      report.scene_build_seconds.push_back(s.at("end").get<double>() - s.at("start").get<double>());
    }
  }
  const bool exited_ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!exited_ok || finished != names.size()) {
    const std::string stopped_at = finished < names.size() ? "frame '" + names[finished] + "'" : "the end of the job";
    const std::string how = WIFEXITED(status) ? "exit code " + std::to_string(WEXITSTATUS(status))
                                              : "signal " + std::to_string(WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    report.failure = ("Blender stopped (" + how + ") at " + stopped_at + " of " + job_json.string() + "; the " +
                std::to_string(finished) + " frames before it are in " + out_dir.string() + ", and " +
                report.log.string() + " says why.");
  }
  return report;
}

}  // namespace ttool::render
