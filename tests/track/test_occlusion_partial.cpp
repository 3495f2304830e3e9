// Issue 7: the bit half inside a wooden beam. The tracker locks on in the air, then the frame
// changes to one where a beam hides the tip half of the spade-bit scene; the pose must stay on
// the truth instead of being pulled back along the axis by the lines at the hidden tip.
#include <gtest/gtest.h>

#include <memory>

#include "synthetic_scene.hpp"
#include "ttool/render/color.hpp"
#include "ttool/render/render.hpp"
#include "ttool/render/scene.hpp"
#include "ttool/track/tracker.hpp"

namespace {

using namespace ttool;
using track::TrackStatus;

// Where the beam's face cuts the bit, model z (mm): the bit runs from z = 0 to its tip at 95.
constexpr double kBeamFaceZ = 47.0;

// A block of wood in the model frame, 40 × 40 mm across: the bit goes into it through the face
// z = kBeamFaceZ, half its length. (A larger beam shades the visible half as well, which turns
// the test into one of lighting.)
std::shared_ptr<TriangleMesh> beam_mesh() {
  auto mesh = std::make_shared<TriangleMesh>();
  const Eigen::Vector3d lo(-20.0, -20.0, kBeamFaceZ), hi(20.0, 20.0, 140.0);
  for (int i = 0; i < 8; ++i)
    mesh->vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh->faces.emplace_back(q[0], q[1], q[2]);
    mesh->faces.emplace_back(q[0], q[2], q[3]);
  }
  return mesh;
}

cv::Mat to_bgr(const render::RenderOutput& out) {
  cv::Mat image(out.height, out.width, CV_8UC3);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      const std::size_t i = 3 * (static_cast<std::size_t>(y) * out.width + x);
      cv::Vec3b& p = image.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c)
        p[2 - c] = static_cast<std::uint8_t>(
            std::lround(255.0f * render::srgb_encode(std::clamp(out.rgb[i + static_cast<std::size_t>(c)], 0.0f, 1.0f))));
    }
  }
  return image;
}

// The scene of synthetic_scene.cpp with the beam added, and the share of the bit's pixels it hides.
struct DrillingFrame {
  cv::Mat bgr;
  double hidden_share = 0.0;
};

const DrillingFrame& drilling_frame() {
  static const DrillingFrame frame = [] {
    render::Scene scene;
    render::SceneObject tool;
    tool.mesh = std::make_shared<TriangleMesh>(test::spade_bit_mesh());
    tool.world_from_model = test::ground_truth_pose();
    tool.material = render::Diffuse{render::Rgb(0.75f, 0.55f, 0.15f), {}, {}, 0.3f, 0.5f};
    tool.instance_id = 1;
    scene.objects.push_back(tool);
    render::SceneObject beam;
    beam.mesh = beam_mesh();
    beam.world_from_model = test::ground_truth_pose();
    beam.material = render::Diffuse{render::Rgb(0.3f, 0.22f, 0.16f), {}, {}, 0.6f, 0.5f};  // dark walnut
    beam.instance_id = 2;
    scene.objects.push_back(beam);
    scene.environment.procedural_seed = 7;
    render::RenderOptions options;
    options.samples_per_pixel = 1;
    options.max_bounces = 1;
    options.full_object_masks = true;
    const auto out = render::render_image(scene, test::tracking_camera(), 11, options);
    // The hidden share: the tool's pixels behind the beam against its whole silhouette.
    const std::vector<std::uint8_t>& whole = out.full_masks.at(1);
    std::size_t all = 0, seen = 0;
    for (std::size_t i = 0; i < whole.size(); ++i) {
      all += whole[i];
      seen += out.instance_mask[i] == 1;
    }
    return DrillingFrame{to_bgr(out), all > 0 ? 1.0 - static_cast<double>(seen) / static_cast<double>(all) : 0.0};
  }();
  return frame;
}

struct Outcome {
  test::PoseError error;
  TrackStatus status;
  double score, visible_share;
};

// Locks on in the air from a rough pose; the bit then shakes in the chuck (a 2 mm, 1.5° jolt) as
// it enters the beam, and the tracker has `frames` frames of the bit in the beam to find it again.
Outcome track_into_the_beam(const track::TrackerConfig& config, int frames) {
  const Pose truth = test::ground_truth_pose();
  track::Tracker tracker(test::spade_bit_model(), test::tracking_camera(), test::perturbed(truth, 3.0, 3.0, 21), config);
  track::FrameResult r;
  for (int i = 0; i < 8; ++i) r = tracker.process(test::clean_frame());
  EXPECT_EQ(r.status, TrackStatus::track);
  tracker.nudge_translation(Axis::x, 2.0);
  tracker.nudge_rotation(Axis::y, 1.5);
  for (int i = 0; i < frames; ++i) r = tracker.process(drilling_frame().bgr);
  return {test::pose_error(r.pose, truth), r.status, r.score, r.visible_share};
}

TEST(OcclusionPartial, BitHalfInABeamStaysOnTheTruth) {
  const DrillingFrame& frame = drilling_frame();
  std::printf("[ metrics  ] the beam hides %.1f %% of the bit's pixels\n", 100.0 * frame.hidden_share);
  ASSERT_GT(frame.hidden_share, 0.3);
  ASSERT_LT(frame.hidden_share, 0.65);

  const Outcome handled = track_into_the_beam(track::TrackerConfig{}, 10);
  track::TrackerConfig unhandled;
  unhandled.line_probability_min = 0.0;
  unhandled.partly_hidden_below = 0.0;
  unhandled.tukey_cutoff_sigmas = 0.0;
  const Outcome naive = track_into_the_beam(unhandled, 10);
  std::printf("[ metrics  ] with occlusion handling: tip %.3f mm, base %.3f mm, axis %.3f deg, %s score %.3f, visible share %.2f\n",
              handled.error.tip_mm, handled.error.base_mm, handled.error.axis_deg,
              std::string(track::to_string(handled.status)).c_str(), handled.score, handled.visible_share);
  std::printf("[ metrics  ] without (every line, no robust weights, no axial hold): tip %.3f mm, base %.3f mm, axis %.3f deg, %s score %.3f\n",
              naive.error.tip_mm, naive.error.base_mm, naive.error.axis_deg, std::string(track::to_string(naive.status)).c_str(),
              naive.score);
  // Within the benchmark's success tolerance (2 mm at tip and base, 2°), still tracking.
  EXPECT_EQ(handled.status, TrackStatus::track);
  EXPECT_LT(handled.error.tip_mm, 2.0);
  EXPECT_LT(handled.error.base_mm, 2.0);
  EXPECT_LT(handled.error.axis_deg, 2.0);
  // The scene is one the plain refiner loses: the hidden paddle's lines drag it off.
  EXPECT_GT(naive.error.tip_mm, 5.0);
}

}  // namespace
