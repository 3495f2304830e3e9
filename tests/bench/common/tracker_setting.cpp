// One TrackerConfig field set from NAME=VALUE on a benchmark's command line.
#include "tracker_setting.hpp"

#include <fmt/format.h>

#include <map>
#include <sstream>
#include <stdexcept>

#include "ttool/core/error.hpp"

namespace ttool::bench {

void apply_tracker_setting(track::TrackerConfig& config, const std::string& setting, const std::string& option) {
  const auto eq = setting.find('=');
  const std::string name = setting.substr(0, eq);
  const std::map<std::string, double*> reals = {
      {"reset_below", &config.reset_below}, {"freeze_below", &config.freeze_below},
      {"contour_prior", &config.contour_prior}, {"function_amplitude", &config.function_amplitude},
      {"function_slope", &config.function_slope}, {"min_variance_segments2", &config.min_variance_segments2},
      {"tikhonov_rotation", &config.tikhonov_rotation}, {"tikhonov_translation", &config.tikhonov_translation},
      {"line_probability_min", &config.line_probability_min}, {"tukey_cutoff_sigmas", &config.tukey_cutoff_sigmas},
      {"partly_hidden_below", &config.partly_hidden_below}, {"axial_hold_weight", &config.axial_hold_weight},
      {"learning_rate_foreground", &config.learning_rate_foreground},
      {"learning_rate_background", &config.learning_rate_background},
      {"histogram_line_length_px", &config.histogram_line_length_px},
      {"mount_axial_weight", &config.mount_axial_weight}, {"mount_learning_rate", &config.mount_learning_rate},
      {"mount_prediction", &config.mount_prediction}, {"mount_shake_weight", &config.mount_shake_weight},
      {"mount_shake_deg", &config.mount_shake_deg}, {"mount_shake_mm", &config.mount_shake_mm},
      {"acquisition_offset_mm", &config.acquisition_offset_mm}, {"acquisition_offset_deg", &config.acquisition_offset_deg},
      {"acquisition_margin", &config.acquisition_margin}, {"freeze_shake_bound", &config.freeze_shake_bound}};
  const std::map<std::string, int*> integers = {
      {"newton_steps_per_pass", &config.newton_steps_per_pass}, {"acquisition_rounds", &config.acquisition_rounds},
      {"function_length", &config.function_length}, {"distribution_length", &config.distribution_length},
      {"histogram_bins", &config.histogram_bins}, {"mount_warmup_frames", &config.mount_warmup_frames},
      {"acquisition_hypotheses", &config.acquisition_hypotheses},
      {"acquisition_generations", &config.acquisition_generations}, {"reset_keeps_mount", &config.reset_keeps_mount}};
  if (eq == std::string::npos) throw Error(fmt::format("{} {} has no `=`; write e.g. {} axial_hold_weight=500.", option, setting, option));
  const std::string value = setting.substr(eq + 1);
  try {
    if (auto r = reals.find(name); r != reals.end()) {
      *r->second = std::stod(value);
    } else if (auto i = integers.find(name); i != integers.end()) {
      *i->second = std::stoi(value);
    } else if (name == "segment_scales") {
      config.segment_scales.clear();
      std::stringstream list(value);
      for (std::string item; std::getline(list, item, ',');) config.segment_scales.push_back(std::stoi(item));
    } else {
      throw Error(fmt::format("{} {}: {} is not a TrackerConfig field the bench can set; see track/include/ttool/track/tracker_config.hpp.",
                              option, setting, name));
    }
  } catch (const std::logic_error&) {
    throw Error(fmt::format("{} {}: `{}` is not a number; write e.g. {} {}=0.5.", option, setting, value, option, name));
  }
}

}  // namespace ttool::bench
