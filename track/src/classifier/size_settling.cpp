#include "ttool/track/size_settling.hpp"

#include <algorithm>

#include "ttool/core/error.hpp"
#include "ttool/track/library_tracker_model.hpp"
#include "ttool/track/tracker.hpp"

namespace ttool::track {

CandidateTools library_candidate_tools(const ToolLibrary& library) {
  CandidateTools tools;
  tools.typology = [&library](const std::string& id) -> std::optional<std::string> {
    if (!library.contains(id)) return std::nullopt;
    return library.get(id).typology;
  };
  tools.tracker_model = [&library](const std::string& id) { return load_tracker_model(library, id); };
  return tools;
}

namespace {
std::string top_typology(const std::vector<RankedTool>& ranked, const CandidateTools& tools) {
  const auto typology = tools.typology(ranked.front().tool_id);
  if (!typology)
    throw Error("the classifier's top tool " + ranked.front().tool_id +
                " is not in the library; give the library the classifier was trained for.");
  return *typology;
}
}  // namespace

std::vector<RankedTool> same_typology_candidates(const std::vector<RankedTool>& ranked, const CandidateTools& tools,
                                                 const SizeSettlingOptions& options) {
  if (ranked.empty()) return {};
  const std::string typology = top_typology(ranked, tools);
  std::vector<RankedTool> out{ranked.front()};
  const std::size_t considered = std::min<std::size_t>(ranked.size(), std::max(1, options.max_candidates));
  for (std::size_t i = 1; i < considered; ++i) {
    const RankedTool& r = ranked[i];
    if (r.probability < options.min_probability) continue;
    if (tools.typology(r.tool_id) == typology) out.push_back(r);
  }
  return out;
}

SettledRanking settle_size(const std::vector<RankedTool>& ranked, const CandidateTools& tools, const Camera& camera,
                           const Pose& initial_pose, const cv::Mat& bgr, const SizeSettlingOptions& options) {
  SettledRanking result;
  result.classifier = ranked;
  result.with_fit = ranked;
  if (ranked.empty()) return result;
  result.typology = top_typology(ranked, tools);
  const std::vector<RankedTool> candidates = same_typology_candidates(ranked, tools, options);
  if (candidates.size() < 2) return result;

  for (const RankedTool& c : candidates) {
    Tracker tracker(tools.tracker_model(c.tool_id), camera, initial_pose, options.tracker);
    FrameResult r;
    for (int pass = 0; pass < std::max(1, options.refine_passes); ++pass) r = tracker.process(bgr);
    result.candidates.push_back({c.tool_id, c.probability, r.score, r.pose});
  }
  // max_element keeps the first of equal scores, i.e. the classifier's order: an uninformative
  // fit changes nothing.
  const auto best = std::max_element(result.candidates.begin(), result.candidates.end(),
                                     [](const FittedCandidate& a, const FittedCandidate& b) { return a.fit_score < b.fit_score; });
  // A fit the tracker itself would not trust (FREEZE) decides nothing.
  if (best->fit_score < options.tracker.freeze_below) return result;
  const auto winner = std::find_if(result.with_fit.begin(), result.with_fit.end(),
                                   [&](const RankedTool& r) { return r.tool_id == best->tool_id; });
  std::rotate(result.with_fit.begin(), winner, winner + 1);
  return result;
}

SettledRanking settle_size(const std::vector<RankedTool>& ranked, const ToolLibrary& library, const Camera& camera,
                           const Pose& initial_pose, const cv::Mat& bgr, const SizeSettlingOptions& options) {
  return settle_size(ranked, library_candidate_tools(library), camera, initial_pose, bgr, options);
}

}  // namespace ttool::track
