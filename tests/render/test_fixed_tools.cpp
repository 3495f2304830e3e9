// Tools the power tool holds fixed (mount.fixed_typologies): their roll about their own axis stays
// in the rig's range, they do not spin while a sequence drills, every other tool's pose is drawn
// as before, and a misspelt typology is refused by name.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "render_fixtures.hpp"
#include "test_data.hpp"
#include "ttool/render/recipe.hpp"
#include "ttool/render/recipe_frame.hpp"
#include "ttool/render/shapes.hpp"
#include "../../render/src/recipe/recipe_internal.hpp"

namespace tr = ttool::render;

namespace {

tr::ToolMount still_mount() {
  tr::ToolMount mount;
  mount.jitter_mm = 0.0;
  mount.jitter_deg = 0.0;
  mount.fixed_typologies = {"chain_saw_blade"};
  mount.fixed_roll_deg = {60.0, 120.0};
  return mount;
}

// The roll about the tool's own axis, degrees in [0, 360): the model's x axis with the mount's
// pitch undone (camera_from_mounted_tool builds Rx(pitch) · Rz(roll) when the yaw is 0).
double roll_deg(const Eigen::Isometry3d& camera_from_model, const tr::ToolMount& mount) {
  const Eigen::Vector3d x = Eigen::AngleAxisd(-mount.axis_pitch_deg * M_PI / 180.0, Eigen::Vector3d::UnitX()) *
                            camera_from_model.linear().col(0);
  const double deg = std::atan2(x.y(), x.x()) * 180.0 / M_PI;
  return deg < 0.0 ? deg + 360.0 : deg;
}

}  // namespace

TEST(FixedTools, TheRollOfAFixedTypologyStaysInTheRigRangeAndOthersAreDrawnAsBefore) {
  const tr::ToolMount mount = still_mount();
  tr::ToolMount turning = mount;
  turning.fixed_typologies.clear();
  const tr::RecipeTool bar = tr::test::rod_tool("chain_saw_blade");
  const tr::RecipeTool bit = tr::test::rod_tool("twist_drill_bit");
  double bar_min = 360.0, bar_max = 0.0, bit_min = 360.0, bit_max = 0.0;
  for (int seed = 0; seed < 200; ++seed) {
    tr::RecipeRandom a(static_cast<std::uint64_t>(seed), "pose"), b(static_cast<std::uint64_t>(seed), "pose");
    const double r = roll_deg(tr::recipe_detail::camera_from_mounted_tool(mount, bar, a), mount);
    bar_min = std::min(bar_min, r);
    bar_max = std::max(bar_max, r);
    tr::RecipeRandom c(static_cast<std::uint64_t>(seed), "pose");
    const Eigen::Isometry3d bit_pose = tr::recipe_detail::camera_from_mounted_tool(mount, bit, c);
    EXPECT_TRUE(bit_pose.isApprox(tr::recipe_detail::camera_from_mounted_tool(turning, bit, b), 1e-15))
        << "listing another typology as fixed moved the bit, seed " << seed;
    bit_min = std::min(bit_min, roll_deg(bit_pose, mount));
    bit_max = std::max(bit_max, roll_deg(bit_pose, mount));
  }
  EXPECT_GE(bar_min, 60.0 - 1e-9);
  EXPECT_LE(bar_max, 120.0 + 1e-9);
  EXPECT_GT(bar_max - bar_min, 50.0) << "the rig's range is drawn, not one value";
  EXPECT_GT(bit_max - bit_min, 300.0) << "a bit turns in its chuck through the whole spin range";
}

TEST(FixedTools, AFixedToolDoesNotSpinWhileTheSequenceDrills) {
  const auto poses = [](const std::string& fixed) {
    const tr::Recipe recipe = tr::parse_recipe(
        std::string("kind: sequence\nseed: 3\n"
                    "camera:\n  inline: {model: pinhole, width: 128, height: 72, fx: 60, fy: 60, cx: 63.5, cy: 35.5}\n"
                    "sequence: {frames: 10, drilling_share: 0.5, vibration_mm: 0, vibration_deg: 0, mount: {fixed_typologies: [") +
            fixed + "]}}\n",
        ttool::test::source_dir() / "recipes" / "render" / "test.yaml");
    tr::RecipeInputs inputs;
    inputs.tools.push_back(tr::test::rod_tool("twist_drill_bit"));
    inputs.tools.push_back(tr::test::rod_tool("chain_saw_blade"));
    std::vector<Eigen::Isometry3d> out;
    for (int index : {7, 9}) {  // both while drilling
      out.push_back(tr::recipe_detail::sample_sequence_frame(recipe, inputs, tr::frame_slot(recipe, index)).instances.at(0).camera_from_model);
    }
    return out;
  };
  const auto spinning = poses("chain_saw_blade");  // scene 0 shows the bit, which turns
  EXPECT_FALSE(spinning[0].isApprox(spinning[1], 1e-6)) << "the bit did not spin while drilling";
  const auto fixed = poses("twist_drill_bit");
  EXPECT_TRUE(fixed[0].isApprox(fixed[1], 1e-12)) << "a tool held fixed spun while drilling";
}

TEST(FixedTools, AMisspeltFixedTypologyIsRefusedWithTheKnownOnes) {
  const auto recipe_with = [](const std::string& typology) {
    return tr::parse_recipe(std::string("kind: classifier\n"
                                        "camera:\n  inline: {model: pinhole, width: 64, height: 48, fx: 40, fy: 40, cx: 31.5, cy: 23.5}\n"
                                        "classifier: {mount: {fixed_typologies: [") +
                                typology + "]}}\n",
                            ttool::test::source_dir() / "recipes" / "render" / "test.yaml");
  };
  const std::vector<std::string> known = {"twist_drill_bit", "chain_saw_blade", "twist_drill_bit"};
  EXPECT_NO_THROW(tr::check_fixed_typologies(recipe_with("chain_saw_blade"), known));
  try {
    tr::check_fixed_typologies(recipe_with("chain_saw_blde"), known);
    FAIL() << "a typology nobody knows was accepted";
  } catch (const std::exception& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("'chain_saw_blde'"), std::string::npos) << message;
    EXPECT_NE(message.find("mount.fixed_typologies"), std::string::npos) << message;
    EXPECT_NE(message.find("test.yaml"), std::string::npos) << message;
    EXPECT_NE(message.find("(known: chain_saw_blade, twist_drill_bit)"), std::string::npos) << message;
  }
}
