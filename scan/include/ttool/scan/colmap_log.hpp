#pragma once
// COLMAP's log lines as progress: what fraction of a stage is done.
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "ttool/core/progress.hpp"

namespace ttool::scan {

enum class ColmapStage {
  Features,  // feature_extractor: "Processed file [i/N]"
  Matching,  // exhaustive_matcher: "Matching block [i/B, j/B]"; sequential_matcher: "Matching image [i/N]"
  Mapping,   // mapper: "Registering image #ID (K)" with K images in the model so far
};

struct LogProgress {
  std::size_t done = 0;
  std::size_t total = 0;
};

// The progress a line reports, or nullopt. `images` is the number of photos (the mapper's total).
std::optional<LogProgress> parse_colmap_progress(ColmapStage stage, std::string_view line, std::size_t images);

// Feeds parsed lines to a ttool::ProgressBar over the photos (features, mapping) or, for matching,
// made on the first progress line (its total comes from the log). The mapper restarts its count
// for a second model; the bar never goes back.
class ColmapProgress {
 public:
  ColmapProgress(ColmapStage stage, std::string label, std::size_t images);
  void line(const std::string& text);
  void finish();

 private:
  ColmapStage stage_;
  std::string label_;
  std::size_t images_;
  std::size_t shown_ = 0;
  std::unique_ptr<ProgressBar> bar_;
};

}  // namespace ttool::scan
