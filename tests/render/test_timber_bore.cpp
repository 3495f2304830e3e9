// The bore a bit leaves in the timber (classifier.timber_bore): a closed, outward-facing box with a
// round blind hole of the bit's width and depth, on the bit's axis; nothing else in the frame moves
// (the beam at most slides across its face to hold the rim).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <string>

#include "render_fixtures.hpp"
#include "test_data.hpp"
#include "ttool/render/recipe.hpp"
#include "ttool/render/recipe_frame.hpp"
#include "ttool/render/shapes.hpp"
#include "../../render/src/recipe/recipe_internal.hpp"

namespace tr = ttool::render;

namespace {

// Signed volume (divergence theorem): positive and equal to the solid's volume when every face
// turns outwards and the surface is closed.
double signed_volume(const ttool::TriangleMesh& m) {
  double v = 0.0;
  for (const auto& f : m.faces) v += m.vertices[f[0]].dot(m.vertices[f[1]].cross(m.vertices[f[2]])) / 6.0;
  return v;
}

// Every edge, with vertices welded by position, is used once in each direction.
bool closed_and_consistent(const ttool::TriangleMesh& m) {
  std::map<std::array<long long, 3>, int> ids;
  const auto id = [&](const Eigen::Vector3d& p) {
    const std::array<long long, 3> key = {std::llround(p.x() * 1e6), std::llround(p.y() * 1e6), std::llround(p.z() * 1e6)};
    return ids.emplace(key, static_cast<int>(ids.size())).first->second;
  };
  std::map<std::pair<int, int>, int> directed;
  for (const auto& f : m.faces) {
    for (int k = 0; k < 3; ++k) ++directed[{id(m.vertices[f[k]]), id(m.vertices[f[(k + 1) % 3]])}];
  }
  for (const auto& [edge, count] : directed) {
    if (count != 1) return false;
    const auto back = directed.find({edge.second, edge.first});
    if (back == directed.end() || back->second != 1) return false;
  }
  return true;
}

tr::recipe_detail::SampledFrame classifier_frame(bool bore, const std::string& typology) {
  const tr::Recipe recipe = tr::parse_recipe(
      std::string("kind: classifier\nseed: 5\n"
                  "camera:\n  inline: {model: pinhole, width: 96, height: 96, fx: 60, fy: 60, cx: 47.5, cy: 47.5}\n"
                  "classifier: {timber_probability: 1, penetration: [0.2, 0.2], clutter_boxes: 1, timber_bore: ") +
          (bore ? "true" : "false") + "}\n",
      ttool::test::source_dir() / "recipes" / "render" / "test.yaml");
  tr::RecipeInputs inputs;
  inputs.tools.push_back(tr::test::rod_tool(typology));
  return tr::recipe_detail::sample_classifier_frame(recipe, inputs, tr::frame_slot(recipe, 0));
}

}  // namespace

TEST(TimberBore, TheBoredBoxIsClosedOutwardAndLosesTheHolesVolume) {
  const Eigen::Vector3d size(300.0, 120.0, 100.0);
  const ttool::TriangleMesh solid = tr::make_box(size);
  const ttool::TriangleMesh bored = tr::make_box_with_bore(size, Eigen::Vector2d(40.0, -15.0), 20.0, 50.0, 64);
  EXPECT_TRUE(closed_and_consistent(bored));
  for (const auto& f : bored.faces) {
    const Eigen::Vector3d& a = bored.vertices[f[0]];
    EXPECT_GT((bored.vertices[f[1]] - a).cross(bored.vertices[f[2]] - a).norm(), 1e-6) << "a triangle without area";
  }
  // The hole is a 68-gon (64 + the 4 corner directions) inscribed in the circle of radius 20.
  const double hole = 50.0 * M_PI * 20.0 * 20.0;
  EXPECT_NEAR(signed_volume(solid) - signed_volume(bored), hole, 0.003 * hole);
  EXPECT_NEAR(signed_volume(solid), size.prod(), 1e-6 * size.prod());
  EXPECT_THROW(tr::make_box_with_bore(size, Eigen::Vector2d(140.0, 0.0), 20.0, 50.0, 64), std::exception) << "rim off the face";
  EXPECT_THROW(tr::make_box_with_bore(size, Eigen::Vector2d(0.0, 0.0), 20.0, 120.0, 64), std::exception) << "through the box";
}

TEST(TimberBore, ABitBoresItsWidthOnItsAxisAndNothingElseMoves) {
  const tr::recipe_detail::SampledFrame solid = classifier_frame(false, "twist_drill_bit");
  const tr::recipe_detail::SampledFrame bored = classifier_frame(true, "twist_drill_bit");
  ASSERT_EQ(solid.scene.objects.size(), bored.scene.objects.size());
  EXPECT_TRUE(solid.scene.world_from_camera.isApprox(bored.scene.world_from_camera, 0.0));
  int changed = 0;
  for (std::size_t i = 0; i < solid.scene.objects.size(); ++i) {
    const auto& a = solid.scene.objects[i];
    const auto& b = bored.scene.objects[i];
    if (a.mesh->faces.size() == b.mesh->faces.size()) {
      EXPECT_TRUE(a.world_from_model.isApprox(b.world_from_model, 0.0)) << "object " << i << " moved";
      continue;
    }
    ++changed;
    // The beam may only slide across, in the plane of its face: the bit's depth in it stays.
    EXPECT_TRUE(a.world_from_model.linear().isApprox(b.world_from_model.linear(), 0.0));
    const Eigen::Vector3d slide = a.world_from_model.inverse() * b.world_from_model.translation();
    EXPECT_NEAR(slide.y(), 0.0, 1e-9);
    // 0.2 × 150 mm in, 5 mm radius.
    const double hole = 30.0 * M_PI * 25.0;
    EXPECT_NEAR(signed_volume(*a.mesh) - signed_volume(*b.mesh), hole, 0.01 * hole);
    // The rim is centred on the bit's axis: the bore's floor centre (the deepest vertex on the
    // hole's axis, the one vertex of the floor's fan every floor triangle shares) lies on it.
    std::map<int, int> uses;
    for (const auto& f : b.mesh->faces) {
      for (int k = 0; k < 3; ++k) ++uses[f[k]];
    }
    int centre = 0;
    for (const auto& [vertex, count] : uses) {
      if (count > uses[centre]) centre = vertex;
    }
    const Eigen::Vector3d floor_centre = b.world_from_model * b.mesh->vertices[static_cast<std::size_t>(centre)];
    const Eigen::Isometry3d& tool = bored.scene.objects[0].world_from_model;
    const Eigen::Vector3d in_tool = tool.inverse() * floor_centre;
    EXPECT_NEAR(std::hypot(in_tool.x(), in_tool.y()), 0.0, 1e-6);
    EXPECT_NEAR(in_tool.z(), 150.0, 1e-6) << "the floor is at the tip";
  }
  EXPECT_EQ(changed, 1) << "exactly the beam is bored";
  // A saw blade is not a bit: its beam stays solid.
  const tr::recipe_detail::SampledFrame blade = classifier_frame(true, "saber_saw_blade");
  const tr::recipe_detail::SampledFrame blade_solid = classifier_frame(false, "saber_saw_blade");
  for (std::size_t i = 0; i < blade.scene.objects.size(); ++i) {
    EXPECT_EQ(blade.scene.objects[i].mesh->faces.size(), blade_solid.scene.objects[i].mesh->faces.size());
  }
}

TEST(TimberBore, ABitNearTheBeamsEdgeSlidesTheBeamUntilTheRimFits) {
  tr::SceneObject beam;
  beam.mesh = std::make_shared<const ttool::TriangleMesh>(tr::make_box(Eigen::Vector3d(300.0, 120.0, 80.0)));
  beam.world_from_model = Eigen::Isometry3d::Identity();
  // The bit's axis along the beam's +y, 35 mm off its middle across: a 5 mm rim needs 2 mm more.
  Eigen::Isometry3d world_from_bit = Eigen::Isometry3d::Identity();
  world_from_bit.linear() = Eigen::AngleAxisd(-M_PI / 2.0, Eigen::Vector3d::UnitX()).toRotationMatrix();  // model z → world y
  world_from_bit.translation() = Eigen::Vector3d(0.0, -190.0, 35.0);  // tip at y = −40: 20 mm in
  const double solid = signed_volume(*beam.mesh);
  tr::recipe_detail::bore_beam(beam, tr::test::rod_tool("twist_drill_bit"), world_from_bit, 20.0);
  EXPECT_NEAR(solid - signed_volume(*beam.mesh), 20.0 * M_PI * 25.0, 0.01 * 20.0 * M_PI * 25.0);
  EXPECT_TRUE(beam.world_from_model.translation().isApprox(Eigen::Vector3d(0.0, 0.0, 2.0), 1e-12))
      << beam.world_from_model.translation().transpose();
  // A beam narrower than the rim stays solid.
  tr::SceneObject thin;
  thin.mesh = std::make_shared<const ttool::TriangleMesh>(tr::make_box(Eigen::Vector3d(300.0, 120.0, 12.0)));
  thin.world_from_model = Eigen::Isometry3d::Identity();
  world_from_bit.translation().z() = 0.0;
  tr::recipe_detail::bore_beam(thin, tr::test::rod_tool("twist_drill_bit"), world_from_bit, 20.0);
  EXPECT_EQ(thin.mesh->faces.size(), 12u);
}
