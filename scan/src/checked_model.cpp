#include "ttool/scan/checked_model.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <optional>
#include <set>

#include "ttool/core/error.hpp"
#include "ttool/scan/camera_check.hpp"

namespace ttool::scan {

namespace {

nlohmann::json offset_json(double offset_mm) {
  return std::isfinite(offset_mm) ? nlohmann::json(offset_mm) : nlohmann::json();
}

std::string offset_text(double offset_mm) {
  return std::isfinite(offset_mm) ? fmt::format("{:.0f} mm from where the board puts it", offset_mm)
                                  : std::string("its board corners give no pose");
}

}  // namespace

CheckedModel scale_and_check_model(SfmResult& sfm_result, SfmOptions& sfm, const ScanOptions& o,
                                   const std::vector<std::string>& names, const scale::Board& board,
                                   const BoardCheck& board_check, const std::function<void(const std::string&)>& warn) {
  CheckedModel out;
  const auto& detections = board_check.detections;
  // Without the board bundle the good cameras miss the board by a few pixels too, so only a
  // bundled model is checked.
  const bool checking = o.board_bundle.has_value();
  std::optional<ModelScale> ms;
  CameraCheck check;
  auto measure = [&] {
    ms.reset();
    check = {};
    try {
      ms = scale_model(sfm_result.model, detections, board, o.scale, o.board_bundle);
    } catch (const Error&) {
      return false;  // scale_model below says why, if another run does not help
    }
    if (checking) check = check_cameras_against_board(ms->metric, detections, board, o.camera_check);
    return check.model_agrees();
  };
  if (o.board_bundle) spdlog::info("scaling, then refining the cameras against the board");
  while (!measure() && out.mapper_runs < o.mapper_runs) {
    warn(ms ? fmt::format("COLMAP's model misses the board's corners by more than {:.1f} px in {} of the {} photos "
                          "that show them, so the mapper runs again with another seed",
                          check.bound_px, check.checked - check.agreeing, check.checked)
            : std::string("the board does not scale COLMAP's model, so the mapper runs again with another seed"));
    sfm.random_seed += 1;
    sfm_result = remap_sfm(o.images, names, o.workdir / "colmap", sfm, std::move(sfm_result));
    ++out.mapper_runs;
  }
  if (!ms) ms = scale_model(sfm_result.model, detections, board, o.scale, o.board_bundle);  // throws the reason
  if (!check.model_agrees()) {
    throw Error(fmt::format("COLMAP's model does not agree with the board after {} runs of its mapper: in {} of the {} "
                            "photos that show the board, its corners land more than {:.1f} px from where the model "
                            "puts them; check that {} describes the printed board and that the tool and board did "
                            "not move between photos, or add photos with more texture around the tool.",
                            out.mapper_runs, check.checked - check.agreeing, check.checked, check.bound_px,
                            o.board->string()));
  }
  if (check.misplaced.empty()) {
    out.scale = std::move(*ms);
    return out;
  }

  SparseModel patched = sfm_result.model;
  repose_misplaced_cameras(patched, check, ms->estimate.sfm_to_board);
  ModelScale again = scale_model(patched, detections, board, o.scale, o.board_bundle);
  const CameraCheck after = check_cameras_against_board(again.metric, detections, board, o.camera_check);
  std::set<std::string> still;
  for (const auto& m : after.misplaced) still.insert(m.name);
  for (const auto& m : check.misplaced) {
    if (still.count(m.name)) continue;
    warn(fmt::format("COLMAP misplaced {} (the board's corners missed its camera by {:.1f} px RMS; it was {}); its "
                     "camera is taken from the board and its feature matches are left out",
                     m.name, m.board_rms_px, offset_text(m.offset_mm)));
    out.reposed.push_back({{"image", m.name}, {"board_rms_px", m.board_rms_px}, {"offset_mm", offset_json(m.offset_mm)}});
  }
  for (const auto& m : after.misplaced) {
    warn(fmt::format("{} is left out: the board's corners miss its camera by {:.1f} px RMS even where the board puts "
                     "it; retake it with more of the board in view",
                     m.name, m.board_rms_px));
    out.left_out.push_back({{"image", m.name}, {"board_rms_px", m.board_rms_px}});
  }
  remove_images(again.metric, still);
  out.scale = std::move(again);
  return out;
}

}  // namespace ttool::scan
