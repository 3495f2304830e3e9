#pragma once
// Pieces the three recipe kinds share: lighting, props, tool placement and finishing a frame.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "ttool/render/dataset_frame.hpp"
#include "ttool/render/recipe.hpp"
#include "ttool/render/recipe_frame.hpp"
#include "ttool/render/recipe_random.hpp"
#include "ttool/render/scene.hpp"

namespace ttool::render::recipe_detail {

// A scene ready to render, with its labels.
struct SampledFrame {
  Scene scene;  // scene.world_from_camera is the camera of the image
  std::vector<FrameInstance> instances;
};

SampledFrame sample_classifier_frame(const Recipe& recipe, const RecipeInputs& inputs, const FrameSlot& slot);
SampledFrame sample_capture_frame(const Recipe& recipe, const RecipeInputs& inputs, const FrameSlot& slot);
SampledFrame sample_sequence_frame(const Recipe& recipe, const RecipeInputs& inputs, const FrameSlot& slot);
// The frame of the recipe's kind; both backends start from it, so they render the same scenes.
SampledFrame sample_frame(const Recipe& recipe, const RecipeInputs& inputs, const FrameSlot& slot);

// --- lighting ---------------------------------------------------------------------------------
// The relative RGB of black-body light at `kelvin`, 1 at 6500 K, unit luminance.
Rgb blackbody_tint(double kelvin);
// A random environment (an HDR map of the recipe or the procedural workshop), normalised to a
// mean radiance of 0.3, tinted, scaled and turned about `up_world`.
EnvironmentDesc sample_environment(const RecipeLighting& lighting, RecipeRandom& rng, const Eigen::Vector3d& up_world,
                                   const Eigen::Vector3d& toward_world);
// As above with fixed choices (a sequence keeps its map and drifts its rotation and intensity).
struct EnvironmentChoice {
  int map = -1;  // index into hdri_maps, -1 for procedural
  std::uint32_t procedural_seed = 1;
  double intensity = 1.0;
  double kelvin = 6500.0;
  double yaw_deg = 0.0;
};
EnvironmentChoice sample_environment_choice(const RecipeLighting& lighting, RecipeRandom& rng);
EnvironmentDesc make_environment(const RecipeLighting& lighting, const EnvironmentChoice& choice,
                                 const Eigen::Vector3d& up_world, const Eigen::Vector3d& toward_world);

// --- props ------------------------------------------------------------------------------------
MaterialDesc sample_tool_finish(const ToolFinishWeights& weights, RecipeRandom& rng);
SceneObject tool_object(const RecipeTool& tool, const Eigen::Isometry3d& world_from_model, MaterialDesc material,
                        std::uint16_t instance_id);
// The label of the one tool every recipe frame shows (instance id 1, as tool_object is given).
FrameInstance single_tool_instance(const RecipeTool& tool, const Eigen::Isometry3d& camera_from_model);
// A box centred at the origin of `world_from_beam`, grain along its x axis.
SceneObject timber_beam(const Eigen::Vector3d& size_mm, const Eigen::Isometry3d& world_from_beam, RecipeRandom& rng);
// Level world: z up, the floor at z = 0.
SceneObject workshop_floor(RecipeRandom& rng);
// Boxes standing on the floor (benches, crates, stacked timber) within `min_r`…`max_r` of
// `centre` (world xy).
void add_clutter(Scene& scene, int count, const Eigen::Vector2d& centre, double min_r, double max_r, RecipeRandom& rng);
// Small boxes and cylinders (a tape roll, a mug, a pencil case) standing on a table whose plane
// is z = 0 with z into it (the board frame): every other one on `page`, the rest within `margin`
// of it; each at least `keep_out` from `centre` and clear of the others.
void add_table_clutter(Scene& scene, int count, const Eigen::AlignedBox2d& page, double margin, const Eigen::Vector2d& centre,
                       double keep_out, RecipeRandom& rng);
// The chuck (drills) holding the tool: a dark cylinder around the model's −z end, unlabelled.
// How much of a bit's shank the chuck hides (0 for tools without a chuck).
// A drill bit (typology *_bit, not a disc): it sits in a chuck and turns, so it bores round holes.
bool is_drill_bit(const RecipeTool& tool);
double chuck_grip_mm(const RecipeTool& tool);
void add_chuck(Scene& scene, const RecipeTool& tool, const Eigen::Isometry3d& world_from_model);

// --- feeding into timber -----------------------------------------------------------------
struct FeedExtent {
  Eigen::Vector3d direction;  // world
  Eigen::Vector3d lead_point = Eigen::Vector3d::Zero();  // world: the vertex furthest along it
  double length = 0.0;        // lead − min
};
FeedExtent feed_extent(const RecipeTool& tool, const Eigen::Isometry3d& world_from_model,
                       const Eigen::Isometry3d& world_from_camera);
// A timber beam whose face, square to the feed, lies `depth_in` mm behind the leading point.
SceneObject beam_at_tip(const FeedExtent& feed, double depth_in, RecipeRandom& rng);
// The hole a bit (typology *_bit) has bored `depth_in` deep into `beam` (from beam_at_tip): round,
// because the bit turns, as wide as the widest part of the bit that has passed the face, on the
// bit's axis. When the rim would run off the beam's face, the beam slides across in its face's
// plane until it fits; nothing for other tools, a depth under 0.5 mm, or a beam narrower than the
// rim (then the beam stays solid). Draws nothing from any random stream.
void bore_beam(SceneObject& beam, const RecipeTool& tool, const Eigen::Isometry3d& world_from_model, double depth_in);

// --- tool placement ---------------------------------------------------------------------------
// Model → camera on the power tool; jitter draws from `rng` (pass a zero-jitter mount for none).
Eigen::Isometry3d camera_from_mounted_tool(const ToolMount& mount, const RecipeTool& tool, RecipeRandom& rng);
// A small rotation of angle |v| (degrees) about v.
Eigen::Matrix3d small_rotation_deg(const Eigen::Vector3d& v);
// The camera's axes for a camera at `eye` looking at `target` with `up` the world's up.
Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up);

// --- finishing --------------------------------------------------------------------------------
// Hue, brightness, temperature, blur, sensor noise, JPEG on 8-bit RGB (row-major, 3 per pixel).
std::vector<std::uint8_t> post_augment(const std::vector<std::uint8_t>& rgb8, int width, int height,
                                       const PostAugmentation& augment, RecipeRandom& rng);
// The frame's 8-bit sRGB as written: the recipe's tone curve, then (classifier sets) the
// post-augmentation seeded from the image's seed. Both backends finish through it.
std::vector<std::uint8_t> finish_rgb8(const Recipe& recipe, const RenderOutput& render, const Camera& camera,
                                      std::uint64_t image_seed);

}  // namespace ttool::render::recipe_detail
