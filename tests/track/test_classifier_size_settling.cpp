// Settling the size with the contour fit (issue 8): two auger-like bits of one typology, Ø20 and
// Ø34, both 235 mm long, rendered through TTool's camera; the classifier's ranking is given the
// wrong size first, and refining both from the user's rough pose must put the right one first.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include "synthetic_scene.hpp"
#include "ttool/core/error.hpp"
#include "ttool/render/color.hpp"
#include "ttool/render/render.hpp"
#include "ttool/render/scene.hpp"
#include "ttool/track/size_settling.hpp"

namespace {

using namespace ttool;

// Shank Ø10 (z 0..60), flight of `diameter` (z 60..215), a cone to a 1 mm point at z = 235.
TriangleMesh auger_like(double diameter) {
  TriangleMesh m;
  ttool::test::add_frustum(m, 5.0, 5.0, 0.0, 60.0, 32);
  ttool::test::add_frustum(m, 0.5 * diameter, 0.5 * diameter, 60.0, 215.0, 48);
  ttool::test::add_frustum(m, 0.5 * diameter, 0.5, 215.0, 235.0, 48);
  return m;
}

const Camera& camera() {
  static const Camera c = test::tracking_camera().resized(640, 360);
  return c;
}

// The onboard view: the chuck end low in the image, the axis pitched 13° up from the optical
// axis and leaning a little to the right.
Pose truth() {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.12, -0.225, 0.974).normalized();
  const Eigen::Vector3d x = Eigen::Vector3d::UnitY().cross(axis).normalized();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = axis.cross(x);
  R.col(2) = axis;
  return make_pose(R, Eigen::Vector3d(-10.0, 55.0, 120.0), "the auger test pose");
}

cv::Mat render_tool(const TriangleMesh& mesh) {
  render::Scene scene;
  render::SceneObject tool;
  tool.mesh = std::make_shared<TriangleMesh>(mesh);
  tool.world_from_model = truth();
  tool.material = render::Diffuse{render::Rgb(0.75f, 0.55f, 0.15f), {}, {}, 0.3f, 0.5f};
  tool.instance_id = 1;
  scene.objects.push_back(tool);
  scene.environment.procedural_seed = 3;
  render::RenderOptions options;
  options.samples_per_pixel = 2;
  options.max_bounces = 1;
  const render::RenderOutput out = render::render_image(scene, camera(), 17, options);
  cv::Mat image(out.height, out.width, CV_8UC3);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const std::size_t i = 3 * (static_cast<std::size_t>(y) * out.width + x) + c;
        image.at<cv::Vec3b>(y, x)[2 - c] =
            static_cast<std::uint8_t>(std::lround(255.0f * render::srgb_encode(std::clamp(out.rgb[i], 0.0f, 1.0f))));
      }
  return image;
}

struct AugerPair {
  std::map<std::string, TriangleMesh> meshes;
  std::map<std::string, track::ViewpointModel> models;
  track::CandidateTools tools() const {
    track::CandidateTools t;
    t.typology = [](const std::string& id) -> std::optional<std::string> {
      if (id.rfind("auger_drill_bit_", 0) == 0) return std::string("auger_drill_bit");
      if (id == "spade_drill_bit_25_150") return std::string("spade_drill_bit");
      return std::nullopt;
    };
    t.tracker_model = [this](const std::string& id) { return models.at(id); };
    return t;
  }
};

const AugerPair& pair() {
  static const AugerPair p = [] {
    AugerPair a;
    track::ViewpointModelOptions options;
    options.sphere_subdivisions = 3;
    options.image_size = 200;
    for (double d : {20.0, 34.0}) {
      const std::string id = "auger_drill_bit_" + std::to_string(static_cast<int>(d)) + "_235";
      a.meshes[id] = auger_like(d);
      a.models[id] = track::build_viewpoint_model(a.meshes[id], options);
    }
    return a;
  }();
  return p;
}

TEST(SizeSettling, TheContourFitPicksTheRenderedAugerSizeOverTheClassifiersTopChoice) {
  const AugerPair& p = pair();
  const Pose rough = test::perturbed(truth(), 3.0, 2.0, 4);
  for (const auto& [shown, wrong] : {std::pair<std::string, std::string>{"auger_drill_bit_34_235", "auger_drill_bit_20_235"},
                                     {"auger_drill_bit_20_235", "auger_drill_bit_34_235"}}) {
    const cv::Mat frame = render_tool(p.meshes.at(shown));
    // The classifier is wrong about the size: it ranks the other auger first.
    const std::vector<track::RankedTool> ranked = {{wrong, 0.55}, {shown, 0.40}, {"spade_drill_bit_25_150", 0.05}};
    const track::SettledRanking s = track::settle_size(ranked, p.tools(), camera(), rough, frame);
    ASSERT_EQ(s.candidates.size(), 2u);
    EXPECT_EQ(s.typology, "auger_drill_bit");
    EXPECT_EQ(s.classifier.front().tool_id, wrong);
    ASSERT_EQ(s.with_fit.size(), 3u);
    EXPECT_EQ(s.with_fit.front().tool_id, shown);
    EXPECT_EQ(s.with_fit[1].tool_id, wrong);
    EXPECT_EQ(s.with_fit[2].tool_id, "spade_drill_bit_25_150");
    const double shown_score = s.candidates[1].fit_score, wrong_score = s.candidates[0].fit_score;
    std::printf("frame shows %s: contour score %.4f for it, %.4f for %s\n", shown.c_str(), shown_score, wrong_score,
                wrong.c_str());
    EXPECT_GT(shown_score, wrong_score + 0.02);
  }
}

TEST(SizeSettling, AFitTheTrackerWouldNotTrustKeepsTheClassifiersOrder) {
  const AugerPair& p = pair();
  // The workshop alone: the auger 2 m to the side, out of view.
  TriangleMesh away = auger_like(34.0);
  for (auto& v : away.vertices) v.x() += 2000.0;
  const cv::Mat frame = render_tool(away);
  const track::SettledRanking first = track::settle_size({{"auger_drill_bit_20_235", 0.55}, {"auger_drill_bit_34_235", 0.45}},
                                                         p.tools(), camera(), truth(), frame);
  ASSERT_EQ(first.candidates.size(), 2u);
  const double score_20 = first.candidates[0].fit_score, score_34 = first.candidates[1].fit_score;
  std::printf("no tool in view: contour scores %.4f (Ø20) and %.4f (Ø34)\n", score_20, score_34);
  EXPECT_LT(std::max(score_20, score_34), track::TrackerConfig{}.freeze_below);
  ASSERT_NE(score_20, score_34);
  // The classifier puts the worse-fitting size first: a fit that decided would swap them.
  const std::string worse = score_20 < score_34 ? "auger_drill_bit_20_235" : "auger_drill_bit_34_235";
  const std::string better = score_20 < score_34 ? "auger_drill_bit_34_235" : "auger_drill_bit_20_235";
  const track::SettledRanking s = track::settle_size({{worse, 0.55}, {better, 0.45}}, p.tools(), camera(), truth(), frame);
  EXPECT_EQ(s.with_fit.front().tool_id, worse);
  EXPECT_EQ(s.with_fit[1].tool_id, better);
}

TEST(SizeSettling, OnlyTheTopToolsTypologyIsRefined) {
  const AugerPair& p = pair();
  const std::vector<track::RankedTool> ranked = {
      {"auger_drill_bit_20_235", 0.7}, {"spade_drill_bit_25_150", 0.2}, {"auger_drill_bit_34_235", 0.1}};
  const auto candidates = track::same_typology_candidates(ranked, p.tools());
  ASSERT_EQ(candidates.size(), 2u);
  EXPECT_EQ(candidates[1].tool_id, "auger_drill_bit_34_235");
  track::SizeSettlingOptions only_two;
  only_two.max_candidates = 2;
  EXPECT_EQ(track::same_typology_candidates(ranked, p.tools(), only_two).size(), 1u);
  // A lone tool of its typology: nothing to settle, both rankings are the classifier's.
  const std::vector<track::RankedTool> spade_first = {{"spade_drill_bit_25_150", 0.9}, {"auger_drill_bit_20_235", 0.1}};
  const auto s = track::settle_size(spade_first, p.tools(), camera(), truth(), cv::Mat(360, 640, CV_8UC3, cv::Scalar::all(0)));
  EXPECT_TRUE(s.candidates.empty());
  EXPECT_EQ(s.with_fit.front().tool_id, "spade_drill_bit_25_150");
  EXPECT_THROW(track::same_typology_candidates({{"unknown_tool", 1.0}}, p.tools()), Error);
}

}  // namespace
