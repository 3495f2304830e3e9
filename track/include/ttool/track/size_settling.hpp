#pragma once
// Settling the size with the model's own fit (issue 8): a classifier tells an auger from a saw
// blade well, but two sizes of one typology (auger Ø20 vs Ø34) differ mostly in scale, which one
// image cannot give it. Each same-typology candidate is refined from the initial pose with the
// contour tracker, and the one whose contour fits the frame best wins.
#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ttool/core/camera.hpp"
#include "ttool/core/library.hpp"
#include "ttool/core/pose.hpp"
#include "ttool/track/classifier.hpp"
#include "ttool/track/tracker_config.hpp"
#include "ttool/track/viewpoint_model.hpp"

namespace ttool::track {

struct SizeSettlingOptions {
  // Candidates: the top tool and, among the classifier's `max_candidates` best, those of the same
  // typology with at least `min_probability`. A one-frame fit from the mount pose is a weak
  // judge on noisy, half-occluded frames, so it only decides where the classifier is unsure: on
  // the benchmark's full frames refining every same-typology candidate lost 4.5 points against the
  // classifier alone (94.5 %), and candidates of at least 0.1 gained 1.5 (docs/benchmarks.md).
  int max_candidates = 3;
  double min_probability = 0.1;
  // Frames of refinement on the same image, each up to TrackerConfig::acquisition_rounds rounds.
  int refine_passes = 2;
  TrackerConfig tracker;
};

struct FittedCandidate {
  std::string tool_id;
  double probability = 0.0;  // the classifier's
  double fit_score = 0.0;    // mean contour probability after refinement (FrameResult::score)
  Pose pose = Pose::Identity();  // T_cm after refinement, mm
};

struct SettledRanking {
  std::vector<RankedTool> classifier;     // the classifier alone
  std::vector<RankedTool> with_fit;       // the same tools, the best-fitting candidate first
  std::vector<FittedCandidate> candidates;  // the refined ones, in the classifier's order
  std::string typology;                   // the top tool's
};

// Where the candidates' typologies and tracker models come from: a library, or memory (tests).
struct CandidateTools {
  std::function<std::optional<std::string>(const std::string& id)> typology;  // nullopt: unknown tool
  std::function<ViewpointModel(const std::string& id)> tracker_model;
};
// Typologies from tool.json, models from `ttool library prepare-tracker` (load_tracker_model).
CandidateTools library_candidate_tools(const ToolLibrary& library);

// The tools among `ranked` that are refined: see SizeSettlingOptions. Throws ttool::Error when
// the top tool is unknown.
std::vector<RankedTool> same_typology_candidates(const std::vector<RankedTool>& ranked, const CandidateTools& tools,
                                                 const SizeSettlingOptions& options = {});

// Refines each candidate from `initial_pose` on `bgr` (the camera's full, distorted frame) and
// re-ranks. With a single candidate nothing is refined and both rankings are the classifier's.
// When even the best fit scores under `options.tracker.freeze_below`, the score at which the
// tracker stops trusting its own pose (a head hidden in the timber, the tool out of view), the
// fit ranking is the classifier's too.
SettledRanking settle_size(const std::vector<RankedTool>& ranked, const CandidateTools& tools, const Camera& camera,
                           const Pose& initial_pose, const cv::Mat& bgr, const SizeSettlingOptions& options = {});
SettledRanking settle_size(const std::vector<RankedTool>& ranked, const ToolLibrary& library, const Camera& camera,
                           const Pose& initial_pose, const cv::Mat& bgr, const SizeSettlingOptions& options = {});

}  // namespace ttool::track
