#pragma once
// Turning one image index of a recipe into a finished DatasetFrame: sample the scene, render it
// through the output camera, tone-map and post-augment. Each frame is a pure function of
// (recipe, inputs, index), so frames can be rendered in any order, on any thread, in shards.
#include <Eigen/Geometry>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ttool/core/colmap_model.hpp"
#include "ttool/core/triangle_mesh.hpp"
#include "ttool/render/dataset_frame.hpp"
#include "ttool/render/recipe.hpp"

namespace ttool {
class ToolLibrary;
}

namespace ttool::render {

struct RecipeTool {
  std::string id;
  std::string typology;
  int obj_id = 0;  // 1-based position in the recipe's tool list (DatasetInfo::tool_ids)
  std::shared_ptr<const TriangleMesh> mesh;  // canonical frame, mm (docs/canonical-frame.md)
  Eigen::AlignedBox3d bounds;
  // Bits and bars are elongated along +z; circular blades are discs about +z.
  bool is_disc() const;
};

// The printed board as a texture: `image` covers the page (board and margins), whose top-left
// corner lies at `page_origin_mm` in the board frame (x right, y down the page, board plane z = 0).
struct BoardTexture {
  std::filesystem::path image;
  Eigen::Vector2d page_size_mm = Eigen::Vector2d::Zero();
  Eigen::Vector2d page_origin_mm = Eigen::Vector2d::Zero();
  Eigen::Vector2d board_size_mm = Eigen::Vector2d::Zero();  // the marker area, from (0, 0)
};

struct RecipeInputs {
  std::vector<RecipeTool> tools;
  std::optional<BoardTexture> board;  // required by capture recipes
};

// A fixed typology (mount.fixed_typologies) outside `known` (the catalogue's and the library's
// typologies) is a misspelling: throws ttool::Error naming the recipe, the word and the known
// ones, rather than leave the tool it meant free to turn about its axis.
void check_fixed_typologies(const Recipe& recipe, std::vector<std::string> known);

// The recipe's tools from the library, in the recipe's order (sorted ids for `tools: all`).
// Throws ttool::Error naming the recipe for an id the library lacks or an empty selection.
std::vector<RecipeTool> load_recipe_tools(const Recipe& recipe, const ToolLibrary& library);

struct FrameSlot {
  int index = 0;  // global image index, 0 … count − 1
  int scene_id = 0;
  int image_id = 0;
};
FrameSlot frame_slot(const Recipe& recipe, int index);
// The scene-level train/val decision (a hash of the recipe seed and the scene id).
bool scene_is_validation(const Recipe& recipe, int scene_id);
// The tool shown in a scene (capture, sequence) or image (classifier): the tools in turn.
const RecipeTool& tool_for_frame(const Recipe& recipe, const RecipeInputs& inputs, const FrameSlot& slot);

// Renders image `index`. Deterministic: the same recipe, inputs and index give identical bytes.
DatasetFrame render_recipe_frame(const Recipe& recipe, const RecipeInputs& inputs, int index);

// --- capture ground truth --------------------------------------------------------------------
// Camera → board frame of one capture view (the same pose render_recipe_frame uses).
Eigen::Isometry3d capture_world_from_camera(const Recipe& recipe, const RecipeInputs& inputs, int scene_id,
                                            int image_id);
// The ground-truth cameras of capture scene `scene_id` as a COLMAP model in mm, world = board
// frame: one camera (the output camera), one image per view with index < `count`, named like
// the files of capture_image_name(); no points.
SparseModel capture_ground_truth(const Recipe& recipe, const RecipeInputs& inputs, int scene_id, int count);
std::string capture_image_name(int image_id);  // "000007.jpg"
// OUT/capture/<scene_id, 6 digits>/
std::filesystem::path capture_scene_dir(const std::filesystem::path& out_dir, int scene_id);

}  // namespace ttool::render
