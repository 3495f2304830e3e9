#pragma once
// The metric model of a board scan, with its cameras checked against the board
// (camera_check.hpp): COLMAP's mapper runs again when its model misses the board, misplaced
// cameras are put where the board puts them, and the ones that still miss it are left out.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ttool/scan/model_scale.hpp"
#include "ttool/scan/scan.hpp"

namespace ttool::scan {

struct CheckedModel {
  ModelScale scale;
  int mapper_runs = 1;
  nlohmann::json reposed = nlohmann::json::array();   // scan.json's reposed_from_board
  nlohmann::json left_out = nlohmann::json::array();  // scan.json's left_out
};

// `sfm_result` and `sfm` (its seed) are updated when the mapper runs again. Throws ttool::Error
// when no run gives a model that agrees with the board, or (scale_model) when the board cannot
// scale it.
CheckedModel scale_and_check_model(SfmResult& sfm_result, SfmOptions& sfm, const ScanOptions& options,
                                   const std::vector<std::string>& names, const scale::Board& board,
                                   const BoardCheck& board_check, const std::function<void(const std::string&)>& warn);

}  // namespace ttool::scan
