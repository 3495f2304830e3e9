// Stages whose issues have not landed yet. Each says so and exits non-zero; a stage moves out
// of this file into its own when it is built.
#include "commands.hpp"

namespace ttool::cli {

void register_scan(CLI::App& app) { add_not_built(app, "scan", "Photos on a marker board to a metric library model", 5); }
void register_scale(CLI::App& app) { add_not_built(app, "scale", "Metric scale from the board's markers", 5); }
void register_mesh(CLI::App& app) { add_not_built(app, "mesh", "Silhouettes and carving to a watertight mesh", 6); }
void register_render(CLI::App& app) { add_not_built(app, "render", "Render datasets from a scene recipe", 4); }
void register_track(CLI::App& app) { add_not_built(app, "track", "Track a library tool in a video", 7); }

}  // namespace ttool::cli
