#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <map>

#include "commands.hpp"
#include "ttool/core/error.hpp"
#include "ttool/version.hpp"

namespace ttool::cli {

namespace {
std::map<CLI::App*, Handler>& handlers() {
  static std::map<CLI::App*, Handler> table;
  return table;
}

int run_chosen(CLI::App& app) {
  for (CLI::App* sub : app.get_subcommands()) {
    if (auto it = handlers().find(sub); it != handlers().end()) return it->second();
    return run_chosen(*sub);
  }
  std::fputs(app.help().c_str(), stdout);
  return app.get_parent() ? 2 : 0;
}
}  // namespace

void on_run(CLI::App* command, Handler handler) { handlers()[command] = std::move(handler); }

void add_not_built(CLI::App& app, const std::string& name, const std::string& description, int issue) {
  CLI::App* sub = app.add_subcommand(name, description + " (not built yet)");
  sub->allow_extras();
  on_run(sub, [name, issue] {
    std::fprintf(stderr, "error: `ttool %s` is not built yet (see issue #%d); nothing was done.\n", name.c_str(), issue);
    return 3;
  });
}

}  // namespace ttool::cli

int main(int argc, char** argv) {
  using namespace ttool::cli;
  CLI::App app{"ttool: metric tool-head models, synthetic datasets and a contour tracker for AR carpentry."};
  app.footer(
      "Examples:\n"
      "  ttool demo                                      run every built stage on the built-in default\n"
      "  ttool library add-toolset recipes/toolsets/ttool-paper.yaml --library lib\n"
      "  ttool library list --library lib\n"
      "  ttool library validate --library lib\n"
      "  ttool library add-mesh drill.obj --id my_drill --units m --library lib\n");
  app.set_version_flag("--version", std::string("ttool ") + ttool::kVersion);
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "Log debug messages");
  app.require_subcommand(0, 1);

  register_demo(app);
  register_library(app);
  register_board(app);
  register_scan(app);
  register_scale(app);
  register_mesh(app);
  register_render(app);
  register_track(app);
  register_train(app);
  register_classify(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  spdlog::set_level(verbose ? spdlog::level::debug : spdlog::level::info);
  spdlog::set_pattern("[%H:%M:%S.%e] %^%l%$ %v");
  try {
    return run_chosen(app);
  } catch (const ttool::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: unexpected failure: %s\n", e.what());
    return 1;
  }
}
