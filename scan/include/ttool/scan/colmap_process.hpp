#pragma once
// COLMAP as a subprocess: finding the executable and running one of its commands with its output
// logged and streamed line by line.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace ttool::scan {

// The COLMAP executable: `requested` when not empty (a path or a name on PATH), else
// $TTOOL_COLMAP when set, else `colmap` on PATH. Throws ttool::Error saying how to install COLMAP
// (`sudo apt install colmap`) when there is none.
std::filesystem::path find_colmap(const std::string& requested = {});

struct ColmapRun {
  int exit_code = 0;                   // the process's exit status; 128 + signal when killed
  std::vector<std::string> last_lines; // the last lines it printed, for error messages
};

// Runs `exe args...` with stdout and stderr joined into one stream: every line is appended to
// `log_path` (created with its folder) and handed to `on_line` as it arrives.
ColmapRun run_colmap(const std::filesystem::path& exe, const std::vector<std::string>& args,
                     const std::filesystem::path& log_path,
                     const std::function<void(const std::string&)>& on_line = {});

}  // namespace ttool::scan
