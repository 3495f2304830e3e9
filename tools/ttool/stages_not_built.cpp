// Stages whose issues have not landed yet. Each says so and exits non-zero; a stage moves out
// of this file into its own when it is built.
#include "commands.hpp"

namespace ttool::cli {

void register_scale(CLI::App& app) { add_not_built(app, "scale", "Metric scale from the board's markers", 5); }

}  // namespace ttool::cli
