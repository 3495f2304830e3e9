#pragma once
// The capture recipe's files beside the BOP dataset: the board texture the renderer lays on the
// table, and per capture the photos, the ground-truth cameras and the board (what `ttool scan`
// takes). Here in tools/ because render must not depend on scale.
#include <filesystem>
#include <vector>

#include "ttool/render/dataset_frame.hpp"
#include "ttool/render/recipe_frame.hpp"

namespace ttool::cli {

// Reads the recipe's board.yaml, rasterises the board (render_board_raster) and writes it to
// OUT/capture/board_texture.png; returns where it lies on the board frame.
render::BoardTexture prepare_capture_board(const render::Recipe& recipe, const std::filesystem::path& out_dir);

// OUT/capture/<scene>/images/<image>.jpg from the frame's final pixels.
void write_capture_photo(const render::Recipe& recipe, const render::DatasetFrame& frame,
                         const std::filesystem::path& out_dir);

// OUT/capture/<scene>/sparse_gt/ (COLMAP text, mm, world = board frame) and board.yaml, for
// every scene that holds one of `indices`.
void write_capture_ground_truth(const render::Recipe& recipe, const render::RecipeInputs& inputs,
                                const std::vector<int>& indices, const std::filesystem::path& out_dir);

}  // namespace ttool::cli
