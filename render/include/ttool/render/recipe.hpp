#pragma once
// Scene recipes: YAML files (recipes/render/*.yaml, docs/formats/render-recipe.md) that say what
// the images of a synthetic dataset show. Three kinds: `classifier` (the tool seen by the camera
// mounted on the power tool, as in TTool), `capture` (a photo set of the tool standing on a
// marker board, for the scan stage) and `sequence` (a tracking sequence: the tool moves through a
// workshop and drills into timber). Lengths in mm, angles in degrees.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ttool/core/camera.hpp"
#include "ttool/render/image_output.hpp"
#include "ttool/render/recipe_random.hpp"

namespace ttool::render {

enum class RecipeKind { classifier, capture, sequence };
std::string_view to_string(RecipeKind kind);

// The written image: an optional crop of the full sensor, then an optional resize. The renderer
// traces the cropped and resized camera directly (Camera::cropped, Camera::resized).
struct RecipeOutput {
  std::optional<std::array<int, 4>> crop;  // x0, y0, width, height in full-sensor pixels
  std::optional<std::array<int, 2>> size;  // width, height
  std::string format = "png";              // png or jpg
  int jpeg_quality = 95;
};

struct RecipeRenderSettings {
  int samples_per_pixel = 32;
  int max_bounces = 8;
  float max_indirect_luminance = 10.0f;
  ToneMapping tone;
};

struct RecipeLighting {
  std::vector<std::filesystem::path> hdri_maps;  // the .hdr/.exr files of `hdri_folder`, sorted
  double procedural_probability = 0.25;          // else a random map of hdri_maps (1 when empty)
  Range intensity{0.7, 1.5};                     // log-uniform factor on the normalised map
  Range temperature_k{3800.0, 7500.0};           // colour temperature of the light's tint
  Range rotation_deg{0.0, 360.0};                // yaw about the vertical
};

// How tool heads are surfaced, as relative weights.
struct ToolFinishWeights {
  double bare_steel = 0.5;
  double black_oxide = 0.25;
  double chrome = 0.15;
  double painted = 0.1;
};

// Where the tool sits relative to the camera on the power tool (camera frame: x right, y down,
// z forward). Elongated tools (bits, bars) have their model origin (the chuck end) at
// `chuck_mm` and their axis (+z) tilted up from the optical axis by `axis_pitch_deg` and
// sideways by `axis_yaw_deg`; flat tools (circular blades) have their arbor centre at
// `disc_centre_mm` with the arbor along camera x.
struct ToolMount {
  Eigen::Vector3d chuck_mm{0.0, 75.0, 25.0};
  double axis_pitch_deg = 13.0;
  double axis_yaw_deg = 0.0;
  Eigen::Vector3d disc_centre_mm{-20.0, 150.0, 160.0};
  double disc_arbor_yaw_deg = 45.0;  // the arbor turned from camera x (blade edge-on) towards +z (face-on)
  double jitter_mm = 3.0;   // 1 sigma per axis: the mount is not rigid
  double jitter_deg = 1.0;  // 1 sigma per axis
  Range spin_deg{0.0, 360.0};  // the tool's rotation about its own axis
  // Tools the power tool holds fixed (chain bars, saber blades: they do not turn about their own
  // axis as a bit in a chuck does): their roll about that axis is the rig's, from
  // `fixed_roll_deg`, and they do not spin while a sequence drills.
  std::vector<std::string> fixed_typologies;
  Range fixed_roll_deg{0.0, 360.0};

  bool holds_fixed(const std::string& typology) const;
};

struct PostAugmentation {
  double hue_shift_deg = 4.0;       // uniform ± this
  Range brightness{0.8, 1.2};       // factor on all channels
  double temperature_shift = 0.06;  // red × (1 + t), blue × (1 − t), t uniform ± this
  double blur_probability = 0.3;
  Range blur_sigma_px{0.3, 1.2};    // Gaussian, in output pixels
  Range noise_sigma{1.0, 4.0};      // sensor noise, 8-bit levels (1 sigma) at mid grey
  double jpeg_probability = 0.5;
  Range jpeg_quality{55.0, 95.0};
};

struct ClassifierSettings {
  int images_per_scene = 50;
  ToolMount mount;
  Range camera_pitch_down_deg{15.0, 45.0};  // how far the optical axis looks below the horizon
  Range camera_height_mm{900.0, 1500.0};    // above the floor
  std::vector<std::filesystem::path> background_images;  // files of `background_folder`, sorted
  double background_image_probability = 0.0;  // a photo on a far wall instead of a workshop
  double timber_probability = 0.5;            // a timber beam in front of the tool tip
  Range penetration{0.0, 0.35};               // how deep the tip is in it, × tool length
  bool timber_bore = false;                   // a bit leaves its round hole in that beam
  int clutter_boxes = 4;                      // benches, crates, stacked timber
  PostAugmentation augment;
};

struct CaptureRing {
  double elevation_deg = 30.0;  // above the board plane
  int views = 12;
};

struct CaptureSettings {
  std::filesystem::path board_yaml;  // the board the tool stands on (docs/formats/board.md)
  std::vector<CaptureRing> rings{{25.0, 10}, {45.0, 10}, {65.0, 8}};
  Range distance_mm{420.0, 520.0};    // camera to the tool's mid-height point
  double aim_jitter_mm = 8.0;         // 1 sigma, where the camera looks
  double roll_jitter_deg = 2.0;       // 1 sigma
  double stand_height_mm = 30.0;      // a block the tool stands in
  double stand_insert_mm = 25.0;      // how deep the shank sits in it
  std::filesystem::path table_texture;  // empty: procedural wood grain
  int clutter_objects = 0;            // boxes and cylinders on the page and the table round it
};

struct SequenceSettings {
  int frames = 60;
  double fps = 30.0;
  ToolMount mount;
  double vibration_mm = 0.4;   // amplitude of the camera's shake on the tool
  double vibration_deg = 0.3;
  double drilling_vibration_factor = 3.0;  // the shake's amplitude while drilling, × the above
  Range approach_mm{500.0, 900.0};  // how far the tip starts from the timber
  Range penetration{0.6, 1.1};      // final depth in the timber, × tool length (≥ 1: fully in)
  double drilling_share = 0.4;      // last part of the frames spent drilling
  Range drill_pitch_down_deg{35.0, 70.0};
  int clutter_boxes = 6;
};

struct RecipeSplit {
  double validation_fraction = 0.1;  // of scenes (sequences), never of frames
};

struct RecipeWriters {
  bool bop = true;
  bool classify = true;
  bool coco = true;
};

struct Recipe {
  std::filesystem::path file;  // where it was read from
  RecipeKind kind = RecipeKind::classifier;
  std::string name;
  std::uint64_t seed = 1;
  int count = 100;                 // images, unless --count says otherwise
  std::vector<std::string> tools;  // empty: every tool of the library ("tools: all")
  Camera camera = Camera::pinhole(1, 1, 1.0, 1.0, 0.0, 0.0);  // the full sensor
  std::string camera_source;                                   // the file, or "inline"
  RecipeOutput output;
  RecipeRenderSettings render;
  RecipeLighting lighting;
  ToolFinishWeights finishes;
  RecipeSplit split;
  RecipeWriters writers;
  ClassifierSettings classifier;
  CaptureSettings capture;
  SequenceSettings sequence;

  // The camera the images are rendered through: `camera` cropped, then resized.
  Camera output_camera() const;
  // Images per scene: classifier images_per_scene, capture views, sequence frames.
  int images_per_scene() const;
};

// Reads a recipe. Relative paths are relative to the recipe's folder; `${VAR}` is replaced by
// the environment variable VAR, and a path naming an unset variable counts as absent (the
// recipe's fallback applies: the inline camera, procedural lighting). Every wrong key or value
// throws ttool::Error naming the file, the line and the key.
Recipe read_recipe(const std::filesystem::path& path);
// `file` names the text in messages and anchors relative paths.
Recipe parse_recipe(const std::string& text, const std::filesystem::path& file);

}  // namespace ttool::render
