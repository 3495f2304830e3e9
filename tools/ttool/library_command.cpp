#include "commands.hpp"

namespace ttool::cli {

void register_library(CLI::App& app) {
  CLI::App* library = app.add_subcommand("library", "Inspect and edit a tool library (models in mm, tool.json, library.json)");
  library->require_subcommand(1);
  register_library_index_commands(*library);
  register_library_import_commands(*library);
  register_library_parametric_commands(*library);
  register_library_tracker_commands(*library);
}

}  // namespace ttool::cli
