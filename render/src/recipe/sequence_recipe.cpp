// The sequence recipe: the camera rides on the power tool (with vibration) through a workshop
// towards a timber beam on trestles, and the tool drills into it, up to full occlusion.
#include <cmath>
#include <memory>

#include "recipe_internal.hpp"
#include "ttool/render/shapes.hpp"

namespace ttool::render::recipe_detail {

namespace {

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

// Everything a sequence shares; drawn from the scene seed only, so every frame agrees.
struct SequencePlan {
  Eigen::Isometry3d camera_from_model;  // mount with its per-sequence jitter
  FeedExtent feed_in_camera;            // feed direction and leading point in the camera frame
  Eigen::Vector3d entry;                // where the tool enters the beam's top face (world)
  Eigen::Vector3d beam_size;
  Eigen::Isometry3d world_from_beam;
  double heading = 0.0, heading_swing = 0.0, pitch = 0.0, pitch_swing = 0.0;
  Eigen::Vector3d offset_start;  // the lead point's sideways offset at the first frame
  double approach = 0.0;         // mm before contact at the first frame
  double penetration = 0.0;      // mm in the wood at the last frame
  double spin_rate_deg_s = 0.0;
  std::array<Eigen::Vector3d, 3> vib_freq_hz, vib_phase;
  EnvironmentChoice light;
  double light_drift_deg = 0.0, flicker_phase = 0.0;
  std::uint64_t props_seed = 0;
};

SequencePlan plan_sequence(const Recipe& recipe, const RecipeTool& tool, int scene_id) {
  const SequenceSettings& s = recipe.sequence;
  const std::uint64_t seed = recipe_scene_seed(recipe.seed, static_cast<std::uint64_t>(scene_id));
  RecipeRandom rng(seed, "sequence");
  SequencePlan plan;
  plan.camera_from_model = camera_from_mounted_tool(s.mount, tool, rng);
  plan.feed_in_camera = feed_extent(tool, plan.camera_from_model, Eigen::Isometry3d::Identity());

  const double beam_angle = rng.uniform(0.0, M_PI);
  const Eigen::Vector3d along(std::cos(beam_angle), std::sin(beam_angle), 0.0);
  const Eigen::Vector3d across = Eigen::Vector3d::UnitZ().cross(along);
  plan.beam_size = Eigen::Vector3d(rng.uniform(2400.0, 4000.0), rng.uniform(140.0, 260.0), rng.uniform(160.0, 320.0));
  const double top = rng.uniform(550.0, 900.0);
  const Eigen::Vector3d centre(rng.uniform(-3000.0, 3000.0), rng.uniform(-3000.0, 3000.0), top - 0.5 * plan.beam_size.z());
  plan.world_from_beam = Eigen::Translation3d(centre) * Eigen::AngleAxisd(beam_angle, Eigen::Vector3d::UnitZ());
  plan.entry = centre + along * (rng.uniform(-0.3, 0.3) * plan.beam_size.x()) +
               across * (rng.uniform(-0.25, 0.25) * plan.beam_size.y()) + Eigen::Vector3d(0, 0, 0.5 * plan.beam_size.z());

  plan.heading = rng.uniform(0.0, 2.0 * M_PI);
  plan.heading_swing = rng.uniform(-0.8, 0.8);
  plan.pitch = rng.uniform(s.drill_pitch_down_deg) * M_PI / 180.0;
  plan.pitch_swing = rng.uniform(-0.3, 0.15);
  plan.offset_start = Eigen::Vector3d(rng.uniform(-400.0, 400.0), rng.uniform(-400.0, 400.0), rng.uniform(0.0, 400.0));
  plan.approach = rng.uniform(s.approach_mm);
  // Full occlusion is the whole visible tool in the wood: a chuck cannot follow it in.
  const double visible = plan.feed_in_camera.length - chuck_grip_mm(tool);
  plan.penetration = std::min(rng.uniform(s.penetration) * plan.feed_in_camera.length, visible);
  plan.spin_rate_deg_s = rng.uniform(300.0, 1500.0) * 6.0;  // rpm → degrees per second
  if (s.mount.holds_fixed(tool.typology)) plan.spin_rate_deg_s = 0.0;  // drawn all the same: the stream stays put
  for (auto& f : plan.vib_freq_hz) f = Eigen::Vector3d(rng.uniform(6.0, 45.0), rng.uniform(6.0, 45.0), rng.uniform(6.0, 45.0));
  for (auto& p : plan.vib_phase) p = Eigen::Vector3d(rng.uniform(0.0, 2 * M_PI), rng.uniform(0.0, 2 * M_PI), rng.uniform(0.0, 2 * M_PI));
  plan.light = sample_environment_choice(recipe.lighting, rng);
  plan.light_drift_deg = rng.uniform(-60.0, 60.0);
  plan.flicker_phase = rng.uniform(0.0, 2.0 * M_PI);
  plan.props_seed = rng.next_u64();
  return plan;
}

// The world rotation that takes camera direction `f_c` to world `d` and keeps camera x level.
Eigen::Matrix3d rig_rotation(const Eigen::Vector3d& f_c, const Eigen::Vector3d& d) {
  const Eigen::Vector3d x_c = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d e1 = f_c.normalized();
  const Eigen::Vector3d e2 = (x_c - x_c.dot(e1) * e1).normalized();
  Eigen::Vector3d level = d.cross(Eigen::Vector3d::UnitZ());
  level = level.norm() < 1e-6 ? Eigen::Vector3d::UnitX() : level.normalized();
  Eigen::Matrix3d camera_basis, world_basis;
  camera_basis << e1, e2, e1.cross(e2);
  world_basis << d, level, d.cross(level);
  return world_basis * camera_basis.transpose();
}

}  // namespace

SampledFrame sample_sequence_frame(const Recipe& recipe, const RecipeInputs& inputs, const FrameSlot& slot) {
  const SequenceSettings& s = recipe.sequence;
  const RecipeTool& tool = tool_for_frame(recipe, inputs, slot);
  const SequencePlan plan = plan_sequence(recipe, tool, slot.scene_id);
  const double t = s.frames > 1 ? static_cast<double>(slot.image_id) / (s.frames - 1) : 0.0;
  const double seconds = slot.image_id / s.fps;
  const double drill_start = 1.0 - s.drilling_share;
  const double approach_phase = drill_start > 0.0 ? smoothstep(t / drill_start) : 1.0;
  const double drilling = t <= drill_start || s.drilling_share <= 0.0 ? 0.0 : (t - drill_start) / s.drilling_share;

  // The path of the tool's leading point: in from the side, onto the entry point, into the wood.
  const double heading = plan.heading + plan.heading_swing * (1.0 - approach_phase);
  const double pitch = plan.pitch + plan.pitch_swing * (1.0 - approach_phase);
  const Eigen::Vector3d d(std::cos(pitch) * std::cos(heading), std::cos(pitch) * std::sin(heading), -std::sin(pitch));
  const double advance = -plan.approach * (1.0 - approach_phase) + plan.penetration * drilling;
  const Eigen::Vector3d lead = plan.entry + d * advance + plan.offset_start * (1.0 - approach_phase);

  Eigen::Isometry3d rig = Eigen::Isometry3d::Identity();  // world ← unshaken camera
  rig.linear() = rig_rotation(plan.feed_in_camera.direction, d);
  rig.translation() = lead - rig.linear() * plan.feed_in_camera.lead_point;
  const double spin = plan.spin_rate_deg_s * std::max(0.0, seconds - drill_start * (s.frames - 1) / s.fps);
  const Eigen::Isometry3d world_from_model =
      rig * plan.camera_from_model * Eigen::AngleAxisd(spin * M_PI / 180.0, Eigen::Vector3d::UnitZ());

  // The camera shakes on its mount, harder while drilling.
  const double shake = drilling > 0.0 ? s.drilling_vibration_factor : 1.0;
  Eigen::Vector3d rot, trans;
  for (int axis = 0; axis < 3; ++axis) {
    rot[axis] = std::sin(2 * M_PI * plan.vib_freq_hz[0][axis] * seconds + plan.vib_phase[0][axis]) +
                0.5 * std::sin(2 * M_PI * plan.vib_freq_hz[1][axis] * seconds + plan.vib_phase[1][axis]);
    trans[axis] = std::sin(2 * M_PI * plan.vib_freq_hz[2][axis] * seconds + plan.vib_phase[2][axis]);
  }
  Eigen::Isometry3d shake_pose = Eigen::Isometry3d::Identity();  // shaken camera ← unshaken camera
  shake_pose.linear() = small_rotation_deg(shake * s.vibration_deg * rot / 1.5);
  shake_pose.translation() = shake * s.vibration_mm * trans;
  const Eigen::Isometry3d camera_from_model = shake_pose * plan.camera_from_model *
                                              Eigen::AngleAxisd(spin * M_PI / 180.0, Eigen::Vector3d::UnitZ());
  const Eigen::Isometry3d world_from_camera = world_from_model * camera_from_model.inverse();

  SampledFrame frame;
  frame.scene.world_from_camera = world_from_camera;
  RecipeRandom finish_rng(recipe_scene_seed(recipe.seed, static_cast<std::uint64_t>(slot.scene_id)), "finish");
  frame.scene.objects.push_back(tool_object(tool, world_from_model, sample_tool_finish(recipe.finishes, finish_rng), 1));
  add_chuck(frame.scene, tool, world_from_model);

  RecipeRandom props(plan.props_seed, "props");
  frame.scene.objects.push_back(workshop_floor(props));
  frame.scene.objects.push_back(timber_beam(plan.beam_size, plan.world_from_beam, props));
  for (const double side : {-0.35, 0.35}) {  // trestles under the beam
    const double top = plan.world_from_beam.translation().z() - 0.5 * plan.beam_size.z();
    SceneObject trestle;
    trestle.mesh = std::make_shared<const TriangleMesh>(make_box(Eigen::Vector3d(80.0, 700.0, top)));
    trestle.world_from_model = plan.world_from_beam * Eigen::Translation3d(side * plan.beam_size.x(), 0.0, -0.5 * plan.beam_size.z() - 0.5 * top);
    Diffuse wood;
    wood.albedo = Rgb(0.55f, 0.42f, 0.28f);
    trestle.material = wood;
    frame.scene.objects.push_back(trestle);
  }
  add_clutter(frame.scene, s.clutter_boxes, plan.entry.head<2>(), 1500.0, 7000.0, props);
  // Fluorescent strips under the roof: the light changes as the tool moves under them.
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d corner(plan.entry.x() + props.uniform(-4000.0, 4000.0), plan.entry.y() + props.uniform(-4000.0, 4000.0), 4200.0);
    frame.scene.add_area_light(corner, Eigen::Vector3d(0.0, 1500.0, 0.0), Eigen::Vector3d(150.0, 0.0, 0.0), Rgb(6.0f, 6.0f, 5.6f));
  }

  EnvironmentChoice light = plan.light;
  light.yaw_deg += plan.light_drift_deg * t;
  light.intensity *= 1.0 + 0.25 * std::sin(2.0 * M_PI * 1.5 * t + plan.flicker_phase);
  frame.scene.environment = make_environment(recipe.lighting, light, Eigen::Vector3d::UnitZ(), Eigen::Vector3d(d.x(), d.y(), 0.0));

  frame.instances.push_back(single_tool_instance(tool, camera_from_model));
  return frame;
}

}  // namespace ttool::render::recipe_detail
