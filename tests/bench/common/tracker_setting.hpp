#pragma once
// `--set NAME=VALUE` on the benchmarks: one TrackerConfig field changed from its default, to
// measure a variant (segment_scales takes a list: 6,4,2,1,1).
#include <string>

#include "ttool/track/tracker_config.hpp"

namespace ttool::bench {

// Throws ttool::Error naming `option` and the setting when the field is unknown or the value is
// not a number.
void apply_tracker_setting(track::TrackerConfig& config, const std::string& setting, const std::string& option);

}  // namespace ttool::bench
