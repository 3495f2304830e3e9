// The capture recipe: the tool standing in a stand on a printed marker board on a table, photographed
// from rings of a hemisphere: the photo set `ttool scan` takes, with exact cameras.
// World = the board frame (x right, y down the page, z into the board; the board plane is z = 0).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "recipe_internal.hpp"
#include "ttool/core/error.hpp"
#include "ttool/render/shapes.hpp"

namespace ttool::render {

using namespace recipe_detail;

namespace {

const Eigen::Vector3d kUp(0.0, 0.0, -1.0);  // out of the board, towards the camera

const BoardTexture& board_of(const Recipe& recipe, const RecipeInputs& inputs) {
  if (!inputs.board) {
    throw Error(fmt::format("{}: a capture recipe needs its board texture; render it with `ttool render`, which reads "
                            "capture.board ({}).", recipe.file.string(), recipe.capture.board_yaml.string()));
  }
  return *inputs.board;
}

// Model → board: the tool upright in its stand at the board's centre.
Eigen::Isometry3d board_from_tool(const Recipe& recipe, const RecipeTool& tool, const BoardTexture& board, double spin) {
  const CaptureSettings& s = recipe.capture;
  const double stand_top = -s.stand_height_mm;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  const Eigen::Vector2d centre = 0.5 * board.board_size_mm;
  if (tool.is_disc()) {
    // On edge in a slotted block: arbor along board x, lowest tooth `stand_insert_mm` deep.
    const double radius = std::max(tool.bounds.max().x(), tool.bounds.max().y());
    pose.linear() = (Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(spin, Eigen::Vector3d::UnitZ())).toRotationMatrix();
    pose.translation() = Eigen::Vector3d(centre.x(), centre.y(), stand_top + s.stand_insert_mm - radius);
  } else {
    // Upright, shank down: model +z along −z of the board.
    pose.linear() = (Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(spin, Eigen::Vector3d::UnitZ())).toRotationMatrix();
    pose.translation() = Eigen::Vector3d(centre.x(), centre.y(), stand_top + s.stand_insert_mm);
  }
  return pose;
}

Eigen::Vector3d tool_centre(const Eigen::Isometry3d& board_from_model, const RecipeTool& tool) {
  return board_from_model * tool.bounds.center();
}

// The stand: a square block round a shank; a slotted bar along the blade for discs (blade plane y–z).
Eigen::Vector3d stand_size_mm(const CaptureSettings& s, const RecipeTool& tool) {
  if (tool.is_disc()) return Eigen::Vector3d(40.0, 120.0, s.stand_height_mm);
  const double side = std::max(30.0, std::max(tool.bounds.max().x(), tool.bounds.max().y()) + 16.0);
  return Eigen::Vector3d(side, side, s.stand_height_mm);
}

// Clear of the stand and the tool, so that clutter never touches what is scanned.
double clutter_keep_out_mm(const Eigen::Vector3d& stand_size, const RecipeTool& tool) {
  const double stand_half_diagonal = 0.5 * stand_size.head<2>().norm();
  const double tool_radius = std::max({tool.bounds.max().x(), tool.bounds.max().y(), -tool.bounds.min().x(), -tool.bounds.min().y()});
  return std::max(stand_half_diagonal, tool_radius) + 25.0;
}

double scene_spin(const Recipe& recipe, int scene_id) {
  RecipeRandom rng(recipe_scene_seed(recipe.seed, static_cast<std::uint64_t>(scene_id)), "capture-spin");
  return rng.uniform(0.0, 2.0 * M_PI);
}

}  // namespace

Eigen::Isometry3d capture_world_from_camera(const Recipe& recipe, const RecipeInputs& inputs, int scene_id, int image_id) {
  const CaptureSettings& s = recipe.capture;
  const BoardTexture& board = board_of(recipe, inputs);
  const FrameSlot slot{scene_id * recipe.images_per_scene() + image_id, scene_id, image_id};
  const RecipeTool& tool = tool_for_frame(recipe, inputs, slot);
  const Eigen::Vector3d target = tool_centre(board_from_tool(recipe, tool, board, scene_spin(recipe, scene_id)), tool);

  int ring_index = 0;
  int view = image_id;
  while (ring_index + 1 < static_cast<int>(s.rings.size()) && view >= s.rings[static_cast<std::size_t>(ring_index)].views) {
    view -= s.rings[static_cast<std::size_t>(ring_index)].views;
    ++ring_index;
  }
  const CaptureRing& ring = s.rings[static_cast<std::size_t>(ring_index)];
  RecipeRandom scene_rng(recipe_scene_seed(recipe.seed, static_cast<std::uint64_t>(scene_id)), fmt::format("ring{}", ring_index));
  const double ring_offset = scene_rng.uniform(0.0, 2.0 * M_PI);
  RecipeRandom rng(recipe_image_seed(recipe.seed, static_cast<std::uint64_t>(slot.index)), "capture-view");
  // Hand-held: even steps round the ring, each a little off.
  const double azimuth = ring_offset + 2.0 * M_PI * (view + rng.uniform(-0.2, 0.2)) / ring.views;
  const double elevation = (ring.elevation_deg + rng.uniform(-3.0, 3.0)) * M_PI / 180.0;
  const double distance = rng.uniform(s.distance_mm);
  const Eigen::Vector3d eye = target + distance * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                                                  std::cos(elevation) * std::sin(azimuth), -std::sin(elevation));
  Eigen::Isometry3d pose = look_at(eye, target + s.aim_jitter_mm * rng.normal3(), kUp);
  pose.linear() = pose.linear() * small_rotation_deg(Eigen::Vector3d(0.0, 0.0, s.roll_jitter_deg * rng.normal()));
  return pose;
}

namespace recipe_detail {

SampledFrame sample_capture_frame(const Recipe& recipe, const RecipeInputs& inputs, const FrameSlot& slot) {
  const CaptureSettings& s = recipe.capture;
  const BoardTexture& board = board_of(recipe, inputs);
  const RecipeTool& tool = tool_for_frame(recipe, inputs, slot);
  const std::uint64_t scene_seed = recipe_scene_seed(recipe.seed, static_cast<std::uint64_t>(slot.scene_id));
  const Eigen::Isometry3d board_from_model = board_from_tool(recipe, tool, board, scene_spin(recipe, slot.scene_id));
  const Eigen::Isometry3d world_from_camera = capture_world_from_camera(recipe, inputs, slot.scene_id, slot.image_id);

  SampledFrame frame;
  frame.scene.world_from_camera = world_from_camera;
  RecipeRandom finish_rng(scene_seed, "finish");
  frame.scene.objects.push_back(tool_object(tool, board_from_model, sample_tool_finish(recipe.finishes, finish_rng), 1));

  // The printed page, lying on the table.
  SceneObject page;
  const Eigen::Vector3d page_corner(board.page_origin_mm.x(), board.page_origin_mm.y(), 0.0);
  page.mesh = std::make_shared<const TriangleMesh>(
      make_quad(page_corner, Eigen::Vector3d(board.page_size_mm.x(), 0, 0), Eigen::Vector3d(0, board.page_size_mm.y(), 0)));
  Diffuse paper;
  paper.texture.path = board.image;
  paper.texture.origin_mm = page_corner;
  paper.texture.u_axis_mm = Eigen::Vector3d(board.page_size_mm.x(), 0, 0);
  paper.texture.v_axis_mm = Eigen::Vector3d(0, board.page_size_mm.y(), 0);
  paper.specular = 0.3f;
  paper.roughness = 0.7f;
  page.material = paper;
  frame.scene.objects.push_back(page);

  // The table just under the paper.
  RecipeRandom props(scene_seed, "props");
  SceneObject table;
  const double half = 1500.0;
  const Eigen::Vector3d centre(0.5 * board.board_size_mm.x(), 0.5 * board.board_size_mm.y(), 0.3);
  table.mesh = std::make_shared<const TriangleMesh>(
      make_quad(centre + Eigen::Vector3d(-half, -half, 0), Eigen::Vector3d(2 * half, 0, 0), Eigen::Vector3d(0, 2 * half, 0)));
  if (!s.table_texture.empty()) {
    Diffuse textured;
    textured.texture.path = s.table_texture;
    textured.texture.origin_mm = centre;
    textured.texture.u_axis_mm = Eigen::Vector3d(600.0, 0, 0);
    textured.texture.v_axis_mm = Eigen::Vector3d(0, 600.0, 0);
    table.material = textured;
    frame.scene.objects.push_back(table);
  } else {
    // A table top of the wood a beam would have, seen from its face.
    SceneObject wood = timber_beam(Eigen::Vector3d(1, 1, 1), Eigen::Isometry3d::Identity(), props);
    table.material = wood.material;
    frame.scene.objects.push_back(table);
  }

  // The stand: a dark block the tool sits in.
  SceneObject stand;
  const Eigen::Vector3d stand_size = stand_size_mm(s, tool);
  stand.mesh = std::make_shared<const TriangleMesh>(make_box(stand_size));
  stand.world_from_model = Eigen::Translation3d(centre.x(), centre.y(), -0.5 * s.stand_height_mm) * Eigen::Isometry3d::Identity();
  Diffuse black;
  black.albedo = Rgb(0.04f, 0.04f, 0.045f);
  black.roughness = 0.5f;
  stand.material = black;
  frame.scene.objects.push_back(stand);

  // What a user leaves on the table, the same in every photo of the scene.
  RecipeRandom clutter_rng(scene_seed, "table-clutter");
  const Eigen::AlignedBox2d page_box(board.page_origin_mm, board.page_origin_mm + board.page_size_mm);
  add_table_clutter(frame.scene, s.clutter_objects, page_box, 80.0, centre.head<2>(), clutter_keep_out_mm(stand_size, tool),
                    clutter_rng);

  RecipeRandom light_rng(scene_seed, "lighting");
  frame.scene.environment = sample_environment(recipe.lighting, light_rng, kUp, Eigen::Vector3d::UnitX());

  frame.instances.push_back(single_tool_instance(tool, world_from_camera.inverse() * board_from_model));
  return frame;
}

}  // namespace recipe_detail

}  // namespace ttool::render
