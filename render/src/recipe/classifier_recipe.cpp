// The classifier recipe: the tool as the camera on the power tool sees it (TTool's view), in a
// random workshop, often with its tip in a timber beam.
#include <cmath>
#include <memory>

#include "recipe_internal.hpp"
#include "ttool/render/shapes.hpp"

namespace ttool::render::recipe_detail {

namespace {

// A photograph on a wall facing the camera, filling the view behind the tool.
SceneObject background_photo(const std::filesystem::path& image, const Eigen::Vector3d& eye,
                             const Eigen::Vector3d& forward_level, RecipeRandom& rng) {
  const double distance = rng.uniform(2500.0, 6000.0);
  const double width = 3.6 * distance;
  const double height = 0.56 * width;
  const Eigen::Vector3d right = forward_level.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d down = -Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d top_left =
      Eigen::Vector3d(eye.x(), eye.y(), 0.0) + forward_level * distance - right * (0.5 * width) + Eigen::Vector3d(0, 0, height);
  SceneObject wall;
  wall.mesh = std::make_shared<const TriangleMesh>(make_quad(top_left, right * width, down * height));
  Diffuse photo;
  photo.texture.path = image;
  photo.texture.origin_mm = top_left;
  photo.texture.u_axis_mm = right * width;
  photo.texture.v_axis_mm = down * height;
  photo.specular = 0.0f;
  wall.material = photo;
  return wall;
}

}  // namespace

SampledFrame sample_classifier_frame(const Recipe& recipe, const RecipeInputs& inputs, const FrameSlot& slot) {
  const ClassifierSettings& s = recipe.classifier;
  const std::uint64_t seed = recipe_image_seed(recipe.seed, static_cast<std::uint64_t>(slot.index));
  RecipeRandom pose_rng(seed, "pose");
  RecipeRandom light_rng(seed, "lighting");
  RecipeRandom prop_rng(seed, "props");
  RecipeRandom finish_rng(seed, "finish");
  const RecipeTool& tool = tool_for_frame(recipe, inputs, slot);

  // Level world: z up, the floor at z = 0; the camera somewhere above it.
  const double pitch = pose_rng.uniform(s.camera_pitch_down_deg) * M_PI / 180.0;
  const double heading = pose_rng.uniform(0.0, 2.0 * M_PI);
  const Eigen::Vector3d forward_level(std::cos(heading), std::sin(heading), 0.0);
  const Eigen::Vector3d forward = std::cos(pitch) * forward_level - std::sin(pitch) * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d eye(pose_rng.uniform(-5000.0, 5000.0), pose_rng.uniform(-5000.0, 5000.0),
                            pose_rng.uniform(s.camera_height_mm));
  const Eigen::Isometry3d world_from_camera = look_at(eye, eye + forward, Eigen::Vector3d::UnitZ());
  const Eigen::Isometry3d camera_from_model = camera_from_mounted_tool(s.mount, tool, pose_rng);
  const Eigen::Isometry3d world_from_model = world_from_camera * camera_from_model;

  SampledFrame frame;
  frame.scene.world_from_camera = world_from_camera;
  frame.scene.objects.push_back(tool_object(tool, world_from_model, sample_tool_finish(recipe.finishes, finish_rng), 1));
  add_chuck(frame.scene, tool, world_from_model);
  frame.scene.objects.push_back(workshop_floor(prop_rng));
  if (prop_rng.chance(s.timber_probability)) {
    const FeedExtent feed = feed_extent(tool, world_from_model, world_from_camera);
    const double depth_in = prop_rng.uniform(s.penetration) * feed.length;
    SceneObject beam = beam_at_tip(feed, depth_in, prop_rng);
    if (s.timber_bore) bore_beam(beam, tool, world_from_model, depth_in);
    frame.scene.objects.push_back(std::move(beam));
  }
  if (!s.background_images.empty() && prop_rng.chance(s.background_image_probability)) {
    const auto& image = s.background_images[static_cast<std::size_t>(prop_rng.index(static_cast<int>(s.background_images.size())))];
    frame.scene.objects.push_back(background_photo(image, eye, forward_level, prop_rng));
  }
  add_clutter(frame.scene, s.clutter_boxes, eye.head<2>(), 1500.0, 6000.0, prop_rng);
  frame.scene.environment = sample_environment(recipe.lighting, light_rng, Eigen::Vector3d::UnitZ(), forward_level);

  frame.instances.push_back(single_tool_instance(tool, camera_from_model));
  return frame;
}

}  // namespace ttool::render::recipe_detail
