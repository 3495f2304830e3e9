#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace ttool::cli {

// Each subcommand lives in its own file and registers itself on the top-level app.
// A handler returns the process exit code; ttool::Error thrown from it is printed as one line.
using Handler = std::function<int()>;

// Sets the handler that runs when `command` was chosen on the command line.
void on_run(CLI::App* command, Handler handler);

// Registers a subcommand that is not built yet: it says so in one sentence and exits non-zero.
void add_not_built(CLI::App& app, const std::string& name, const std::string& description, int issue);

void register_demo(CLI::App& app);
void register_library(CLI::App& app);
void register_board(CLI::App& app);
void register_scan(CLI::App& app);
void register_scale(CLI::App& app);
void register_mesh(CLI::App& app);
void register_render(CLI::App& app);
void register_track(CLI::App& app);
void register_train(CLI::App& app);
void register_classify(CLI::App& app);

// `ttool library ...` subcommands, one file each.
void register_library_index_commands(CLI::App& library);     // list, show, validate, export-ttool
void register_library_import_commands(CLI::App& library);    // add-mesh
void register_library_parametric_commands(CLI::App& library);  // add-parametric, add-toolset, preview
void register_library_tracker_commands(CLI::App& library);     // prepare-tracker

}  // namespace ttool::cli
