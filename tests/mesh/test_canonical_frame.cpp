// The canonical frame recovered from catalogue models moved by random rigid motions: the
// generator's own frame is the truth (docs/canonical-frame.md).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <optional>
#include <random>
#include <utility>

#include "test_data.hpp"
#include "test_mesh_qa_shapes.hpp"
#include "ttool/core/error.hpp"
#include "ttool/mesh/canonical_frame.hpp"
#include "ttool/mesh/parametric/parametric_tool.hpp"
#include "ttool/mesh/parametric/toolset.hpp"

namespace {

using namespace ttool::mesh;

ttool::TriangleMesh catalogue_model(const std::string& id) {
  static const Toolset toolset = read_toolset(ttool::test::source_dir() / "recipes/toolsets/ttool-paper.yaml");
  return generate_parametric_tool(resolve_parametric_tool(id, &toolset), GenerationOptions{});
}

Eigen::Isometry3d random_motion(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)) * 200.0;
  return T;
}

double degrees_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
}

struct Recovered {
  double axis_deg;
  double origin_mm;
  double x_deg_mod_half_turn;  // angle between the x axes, ignoring the sign
  bool axis_sign_right;
  CanonicalFrame frame;
};

// Moves the model by a random motion, recovers the frame, and compares it with the motion. A
// blade stands on its edge, up `up_off_x_deg` from its +x in its plane; bits stand tip up.
Recovered recover(const ttool::TriangleMesh& model, ToolShape shape, std::uint64_t seed, double up_off_x_deg = 0.0) {
  const Eigen::Isometry3d input_from_canonical = random_motion(seed);
  CanonicalFrameOptions options;
  options.shape = shape;
  const Eigen::Vector3d blade_up = Eigen::AngleAxisd(up_off_x_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d::UnitX();
  options.up = input_from_canonical.linear() * (shape == ToolShape::disc ? blade_up : Eigen::Vector3d::UnitZ());
  const CanonicalFrame frame = canonical_frame(transformed_mesh(model, input_from_canonical), options);
  const Eigen::Isometry3d error = frame.canonical_from_input * input_from_canonical;  // identity when exact
  Recovered r;
  r.axis_deg = degrees_between(error.linear() * Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ());
  r.axis_sign_right = (error.linear() * Eigen::Vector3d::UnitZ()).z() > 0.0;
  r.origin_mm = error.translation().norm();
  const Eigen::Vector3d x = error.linear() * Eigen::Vector3d::UnitX();
  r.x_deg_mod_half_turn = std::min(degrees_between(x, Eigen::Vector3d::UnitX()), degrees_between(-x, Eigen::Vector3d::UnitX()));
  r.frame = frame;
  return r;
}

void print(const std::string& id, const Recovered& r) {
  std::printf("[ figures  ] %s: axis %.4f deg, origin %.4f mm, x (mod 180) %.3f deg, length %.3f mm, diameter %.3f mm\n",
              id.c_str(), r.axis_deg, r.origin_mm, r.x_deg_mod_half_turn, r.frame.length_mm, r.frame.diameter_mm);
}

TEST(CanonicalFrame, TwistDrillBitAxisOriginAndSizeFromAnyPose) {
  const auto model = catalogue_model("twist_drill_bit_32_165");
  for (std::uint64_t seed : {1, 2, 3}) {
    const Recovered r = recover(model, ToolShape::bit, seed);
    print("twist_drill_bit_32_165", r);
    EXPECT_LT(r.axis_deg, 0.1);
    EXPECT_TRUE(r.axis_sign_right);
    EXPECT_LT(r.origin_mm, 0.05);
    EXPECT_NEAR(r.frame.length_mm, 165.0, 0.05);
    EXPECT_NEAR(r.frame.diameter_mm, 32.0, 0.05);
    // x follows the fluted body's sections along their helix to the tip (docs/wrap.md); the
    // point's own two slabs alone left it 16.7° off.
    EXPECT_LT(r.x_deg_mod_half_turn, 0.5);
  }
}

TEST(CanonicalFrame, SpadeBitPaddleLiesAlongX) {
  const auto model = catalogue_model("spade_drill_bit_25_150");
  for (std::uint64_t seed : {4, 5}) {
    const Recovered r = recover(model, ToolShape::bit, seed);
    print("spade_drill_bit_25_150", r);
    EXPECT_LT(r.axis_deg, 0.1);
    EXPECT_TRUE(r.axis_sign_right);
    EXPECT_LT(r.origin_mm, 0.05);
    EXPECT_NEAR(r.frame.length_mm, 150.0, 0.05);
    EXPECT_LT(r.x_deg_mod_half_turn, 0.5);
  }
}

// A pressed paddle's normal fixes the roll: x follows the given plate, not the point. A normal
// along the axis (no paddle to speak of) is ignored.
TEST(CanonicalFrame, APressedPaddlesNormalFixesTheRoll) {
  const auto model = catalogue_model("spade_drill_bit_25_150");
  const Eigen::Isometry3d input_from_canonical = random_motion(6);
  const ttool::TriangleMesh moved = transformed_mesh(model, input_from_canonical);
  const auto x_error_deg = [&](const std::optional<Eigen::Vector3d>& normal_in_canonical, double expected_roll_deg) {
    CanonicalFrameOptions options;
    options.up = input_from_canonical.linear() * Eigen::Vector3d::UnitZ();
    if (normal_in_canonical) options.flat_normal = input_from_canonical.linear() * *normal_in_canonical;
    const CanonicalFrame frame = canonical_frame(moved, options);
    const Eigen::Isometry3d error = frame.canonical_from_input * input_from_canonical;
    // The recovered x in the generator's frame.
    const Eigen::Vector3d x = error.linear().transpose() * Eigen::Vector3d::UnitX();
    const double roll = expected_roll_deg * M_PI / 180.0;
    const Eigen::Vector3d want(std::cos(roll), std::sin(roll), 0.0);
    return std::min(degrees_between(x, want), degrees_between(-x, want));
  };
  // The paddle's plane is the generator's x-z plane, so its normal is y.
  EXPECT_LT(x_error_deg(Eigen::Vector3d::UnitY(), 0.0), 0.01);
  // A plate turned 7° about the axis (as a scan's may be): x turns with it.
  const Eigen::Vector3d turned = Eigen::AngleAxisd(7.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d::UnitY();
  EXPECT_LT(x_error_deg(turned, 7.0), 0.01);
  EXPECT_GT(x_error_deg(turned, 0.0), 6.9) << "the plate, not the point, must set x";
  // Within 30° of the axis the normal says nothing about the roll: the point decides, as before.
  const Eigen::Vector3d along = Eigen::AngleAxisd(20.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()) * Eigen::Vector3d::UnitZ();
  EXPECT_LT(x_error_deg(along, 0.0), 0.5);
}

// The head's sections followed along their helix to the tip. The point's two slabs alone gave
// 19.0° (brad point) and 55° (auger); the single-flight auger's asymmetric head also tilts its
// axis by 0.11° and moves the origin 0.46 mm.
TEST(CanonicalFrame, BradPointAndAugerBitsXFollowsTheirHeads) {
  struct Case {
    std::string id;
    double axis_deg, origin_mm, x_deg;
  };
  for (const Case& c : {Case{"brad_point_drill_bit_20_150", 0.01, 0.01, 3.5}, Case{"auger_drill_bit_20_235", 0.15, 0.5, 17.0}}) {
    const auto model = catalogue_model(c.id);
    for (std::uint64_t seed : {9, 10}) {
      const Recovered r = recover(model, ToolShape::bit, seed);
      print(c.id, r);
      EXPECT_LT(r.axis_deg, c.axis_deg) << c.id;
      EXPECT_TRUE(r.axis_sign_right) << c.id;
      EXPECT_LT(r.origin_mm, c.origin_mm) << c.id;
      EXPECT_LT(r.x_deg_mod_half_turn, c.x_deg) << c.id;
    }
  }
}

TEST(CanonicalFrame, SelfFeedingBitAxisAndOrigin) {
  const auto model = catalogue_model("self_feeding_bit_40_90");
  const Recovered r = recover(model, ToolShape::bit, 6);
  print("self_feeding_bit_40_90", r);
  EXPECT_LT(r.axis_deg, 0.1);
  EXPECT_LT(r.origin_mm, 0.05);
  EXPECT_NEAR(r.frame.length_mm, 90.0, 0.05);
}

// A self-feeding bit as a scan gives it: the lowest 25 mm of shank hidden in the stand (a flat
// cut) and a hull bulge on one side of the head (1.6 % of the volume). Its visible part spreads
// wider across the head than along it: the principal axis of largest spread lay across the head
// (85.5 deg off), the one nearest to up was 4.5 deg off (session 14's scanned self-feeding bit was
// 6.4 deg off); the line from the shank to the point is 0.02 deg off.
TEST(CanonicalFrame, ScannedSelfFeedingBitWithAHullBulgeKeepsItsAxis) {
  ttool::TriangleMesh model = catalogue_model("self_feeding_bit_50_90");
  for (auto& v : model.vertices) v.z() = std::max(v.z(), 25.0);
  model = ttool::test::merged(model, ttool::test::box({24.0, -3.0, 62.0}, {4.0, 6.0, 20.0}));
  for (std::uint64_t seed : {7, 8}) {
    const Eigen::Isometry3d input_from_canonical = random_motion(seed);
    CanonicalFrameOptions options;
    options.up = input_from_canonical.linear() * Eigen::Vector3d::UnitZ();
    options.hidden_length_mm = 25.0;
    const CanonicalFrame frame = canonical_frame(transformed_mesh(model, input_from_canonical), options);
    const Eigen::Isometry3d error = frame.canonical_from_input * input_from_canonical;
    const double axis_deg = degrees_between(error.linear() * Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ());
    std::printf("[ figures  ] scanned self-feeding bit, seed %d: axis %.3f deg, origin %.3f mm, length %.3f mm\n",
                static_cast<int>(seed), axis_deg, error.translation().norm(), frame.length_mm);
    EXPECT_LT(axis_deg, 0.3);
    EXPECT_LT(error.translation().norm(), 0.3);
    EXPECT_NEAR(frame.length_mm, 90.0, 0.1);
  }
}

TEST(CanonicalFrame, CircularSawBladeArborAxisCentreAndToothDirection) {
  const auto model = catalogue_model("circular_saw_blade_makita_190");  // 24 teeth: a 15° pitch
  // Up 5° and 6.5° from tooth 0 either way: x must still land on tooth 0, as the catalogue has it,
  // where up itself would leave the teeth up to half a pitch out of step.
  const std::pair<std::uint64_t, double> cases[] = {{7, 0.0}, {8, 5.0}, {9, -6.5}};
  for (const auto& [seed, up_off_deg] : cases) {
    const Recovered r = recover(model, ToolShape::disc, seed, up_off_deg);
    print("circular_saw_blade_makita_190", r);
    EXPECT_LT(r.axis_deg, 0.1);  // signed: the teeth point counter-clockwise about +z
    EXPECT_LT(r.origin_mm, 0.05);
    EXPECT_NEAR(r.frame.diameter_mm, 190.0, 0.05);
    EXPECT_LT(r.x_deg_mod_half_turn, 0.1) << "x on tooth 0's cutting corner, up " << up_off_deg << "° off it";
  }
}

// A toothed disc with the chord its slotted stand hides cut off, as a scan gives it: a prism on
// a star-shaped outline (sawtooth rim of radius `radius`, flat below y = cut - radius).
ttool::TriangleMesh cut_toothed_disc(double radius, int teeth, double tooth_mm, double cut_mm, double thickness) {
  ttool::TriangleMesh m;
  const int n = 1440;
  for (double z : {-0.5 * thickness, 0.5 * thickness}) {
    for (int i = 0; i < n; ++i) {
      const double a = 2 * M_PI * i / n;
      const double along = std::fmod(a * teeth / (2 * M_PI), 1.0);
      double r = radius - tooth_mm * along;
      if (std::sin(a) < 0.0) r = std::min(r, (radius - cut_mm) / -std::sin(a));
      m.vertices.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
    m.vertices.emplace_back(0, 0, z);
  }
  const int bottom_centre = n, top = n + 1, top_centre = 2 * n + 1;
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.faces.push_back({top_centre, top + i, top + j});
    m.faces.push_back({bottom_centre, j, i});
    m.faces.push_back({i, j, top + j});
    m.faces.push_back({i, top + j, top + i});
  }
  return m;
}

TEST(CanonicalFrame, ScannedBladeWithTheStandsChordCutOffKeepsItsCentre) {
  // 190 mm over the teeth, 24 teeth of 6 mm, the lowest 25 mm hidden in the stand.
  const ttool::TriangleMesh blade = cut_toothed_disc(95.0, 24, 6.0, 25.0, 1.4);
  for (std::uint64_t seed : {3, 4}) {
    const Eigen::Isometry3d input_from_blade = random_motion(seed);
    CanonicalFrameOptions options;
    options.shape = ToolShape::disc;
    // Up 4° off +y, as a blade stands a little turned in its slot.
    options.up = input_from_blade.linear() * (Eigen::AngleAxisd(4.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d::UnitY());
    const CanonicalFrame frame = canonical_frame(transformed_mesh(blade, input_from_blade), options);
    const Eigen::Vector3d centre = frame.canonical_from_input * input_from_blade.translation();
    std::printf("[ figures  ] cut blade, seed %d: centre off by %.3f mm, diameter %.3f mm, thickness %.3f mm\n",
                static_cast<int>(seed), centre.norm(), frame.diameter_mm, frame.length_mm);
    EXPECT_LT(centre.norm(), 0.3) << "the centre of the tooth circle, not of the cut disc's area";
    EXPECT_NEAR(frame.diameter_mm, 190.0, 0.3);
    EXPECT_NEAR(frame.length_mm, 1.4, 0.01);
    // The tip nearest up is at 90°, six whole pitches from the one at +x; the cut hides four teeth.
    const Eigen::Vector3d x_in_blade = (frame.canonical_from_input * input_from_blade).linear().transpose() * Eigen::Vector3d::UnitX();
    const double tip_deg = std::atan2(x_in_blade.y(), x_in_blade.x()) * 180.0 / M_PI;
    std::printf("[ figures  ] cut blade, seed %d: x at %.3f deg (a tip at 90)\n", static_cast<int>(seed), tip_deg);
    EXPECT_NEAR(tip_deg, 90.0, 0.2) << "x on the tip nearest up";
  }
}

TEST(CanonicalFrame, APlainDiscHasNoTeethToTurnTo) {
  // No teeth, the stand's chord cut off: nothing periodic on the rim, so x stays the up direction.
  const ttool::TriangleMesh disc = cut_toothed_disc(95.0, 24, 0.0, 25.0, 1.4);
  const Eigen::Isometry3d input_from_disc = random_motion(5);
  CanonicalFrameOptions options;
  options.shape = ToolShape::disc;
  const Eigen::Vector3d up_in_disc = Eigen::AngleAxisd(4.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d::UnitY();
  options.up = input_from_disc.linear() * up_in_disc;
  const CanonicalFrame frame = canonical_frame(transformed_mesh(disc, input_from_disc), options);
  const Eigen::Vector3d x_in_disc = (frame.canonical_from_input * input_from_disc).linear().transpose() * Eigen::Vector3d::UnitX();
  EXPECT_LT(degrees_between(x_in_disc, up_in_disc), 1e-6);
  EXPECT_NE(frame.convention.find("no periodic teeth"), std::string::npos) << frame.convention;
}

TEST(CanonicalFrame, HiddenShankMovesTheOriginDownTheAxis) {
  const auto model = catalogue_model("twist_drill_bit_32_165");
  CanonicalFrameOptions options;
  options.up = Eigen::Vector3d::UnitZ();
  options.hidden_length_mm = 25.0;
  const auto frame = canonical_frame(model, options);
  EXPECT_NEAR(frame.length_mm, 190.0, 0.05);
  EXPECT_NEAR((frame.canonical_from_input * Eigen::Vector3d::Zero()).z(), 25.0, 0.05);
}

TEST(CanonicalFrame, RefusesOpenOrInsideOutMeshes) {
  auto message = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const ttool::Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message([] { canonical_frame(ttool::TriangleMesh{}, CanonicalFrameOptions{}); }).find("no faces"),
            std::string::npos);
  const auto inside_out = ttool::test::inverted(ttool::test::polygon_prism(16, 5.0, 40.0));
  EXPECT_NE(message([&] { canonical_frame(inside_out, CanonicalFrameOptions{}); }).find("volume"), std::string::npos);
  EXPECT_EQ(tool_shape_of_id("circular_saw_blade_makita_190"), ToolShape::disc);
  EXPECT_EQ(tool_shape_of_id("self_feeding_bit_40_90"), ToolShape::bit);
  EXPECT_EQ(tool_shape_of_id("chain_saw_blade_f_250"), ToolShape::bar);
  EXPECT_NE(message([] { tool_shape_of_id("hammer_20"); }).find("hammer_20"), std::string::npos);
}

}  // namespace
