#pragma once
// The paper's metrics (TTool, Settimi et al. 2024): position error of the tool's tip and base and
// the angle between the estimated and true tool axes; summaries over frames; TTool's published
// per-tool figures; and what machine the figures were taken on.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "ttool/core/pose.hpp"

namespace ttool::bench {

// Tip and base: the ends of the model's axis (+z, docs/canonical-frame.md) within its bounding
// box, z_max and z_min.
struct ToolAxis {
  double base_z_mm = 0.0;
  double tip_z_mm = 0.0;
};

struct FrameError {
  double tip_mm = 0.0;
  double base_mm = 0.0;
  double axis_deg = 0.0;
  // The base's error along the true tool axis (signed, + towards the tip): the direction a bit's
  // sides do not show, so it is reported apart.
  double axial_mm = 0.0;
};
FrameError frame_error(const Pose& estimate, const Pose& truth, const ToolAxis& axis);
// Within 2 mm at both tip and base and 2° on the axis: the benchmark's success.
bool frame_succeeds(const FrameError& error);

double mean(const std::vector<double>& values);
// The q-quantile (0..1) by linear interpolation between order statistics.
double quantile(std::vector<double> values, double q);

// TTool's evaluation (eval_results.csv): the mean over sessions of each tool's tip, base and axis
// errors.
struct PublishedErrors {
  double tip_mm = 0.0, base_mm = 0.0, axis_deg = 0.0;
  int sessions = 0;
};
std::map<std::string, PublishedErrors> read_ttool_results(const std::filesystem::path& csv);

// "CPU model, N cores, load a b c" from /proc.
std::string machine_description();
// Load average over the last minute.
double load_average();

}  // namespace ttool::bench
