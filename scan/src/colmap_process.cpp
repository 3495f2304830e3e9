#include "ttool/scan/colmap_process.hpp"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>

#include "ttool/core/error.hpp"

namespace ttool::scan {

namespace {

bool is_executable(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

std::filesystem::path search_path(const std::string& name) {
  if (name.find('/') != std::string::npos) return is_executable(name) ? std::filesystem::path(name) : std::filesystem::path();
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = dirs.substr(start, end - start);
    if (!dir.empty() && is_executable(std::filesystem::path(dir) / name)) return std::filesystem::path(dir) / name;
    start = end + 1;
  }
  return {};
}

}  // namespace

std::filesystem::path find_colmap(const std::string& requested) {
  std::string name = requested;
  std::string source = "--colmap";
  if (name.empty()) {
    if (const char* env = std::getenv("TTOOL_COLMAP"); env && *env) {
      name = env;
      source = "$TTOOL_COLMAP";
    } else {
      name = "colmap";
      source = "PATH";
    }
  }
  const std::filesystem::path exe = search_path(name);
  if (exe.empty()) {
    throw Error(fmt::format("COLMAP was not found ({} gives '{}'); install it with `sudo apt install colmap`, or "
                            "name the executable with --colmap PATH.",
                            source, name));
  }
  return exe;
}

ColmapRun run_colmap(const std::filesystem::path& exe, const std::vector<std::string>& args,
                     const std::filesystem::path& log_path, const std::function<void(const std::string&)>& on_line) {
  std::filesystem::create_directories(log_path.parent_path());
  std::ofstream log(log_path, std::ios::app);
  if (!log) throw Error(fmt::format("cannot write the COLMAP log {}: check the permissions of --out.", log_path.string()));
  log << "$ " << exe.string();
  for (const auto& a : args) log << ' ' << a;
  log << '\n';

  int fds[2];
  if (::pipe(fds) != 0) throw Error(fmt::format("cannot start COLMAP ({}): the system is out of file descriptors.", std::strerror(errno)));
  // COLMAP's progress lines would sit in a 4 KB stdio buffer when its output is a pipe; stdbuf
  // makes them line-buffered so the progress bar moves as COLMAP works.
  std::vector<std::string> argv_storage;
  if (is_executable("/usr/bin/stdbuf")) argv_storage = {"/usr/bin/stdbuf", "-oL", "-eL"};
  argv_storage.push_back(exe.string());
  argv_storage.insert(argv_storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);

  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw Error(fmt::format("cannot start COLMAP ({}): the system cannot create a process.", std::strerror(errno)));
  }
  if (pid == 0) {
    ::dup2(fds[1], STDOUT_FILENO);
    ::dup2(fds[1], STDERR_FILENO);
    ::close(fds[0]);
    ::close(fds[1]);
    ::execv(argv[0], argv.data());
    std::fprintf(stderr, "cannot run %s: %s\n", argv[0], std::strerror(errno));
    ::_exit(127);
  }
  ::close(fds[1]);

  ColmapRun run;
  std::deque<std::string> tail;
  std::string pending;
  char buffer[4096];
  auto emit = [&](std::string line) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    log << line << '\n' << std::flush;  // the log is read while COLMAP runs
    if (on_line) on_line(line);
    tail.push_back(std::move(line));
    if (tail.size() > 20) tail.pop_front();
  };
  for (;;) {
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    pending.append(buffer, static_cast<std::size_t>(n));
    std::size_t nl;
    while ((nl = pending.find('\n')) != std::string::npos) {
      emit(pending.substr(0, nl));
      pending.erase(0, nl + 1);
    }
  }
  if (!pending.empty()) emit(pending);
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  run.last_lines.assign(tail.begin(), tail.end());
  return run;
}

}  // namespace ttool::scan
