#include "synthetic_scene.hpp"

#include <cmath>
#include <memory>
#include <random>

#include "test_data.hpp"
#include "ttool/core/camera_io.hpp"
#include "ttool/render/color.hpp"
#include "ttool/render/render.hpp"
#include "ttool/render/scene.hpp"

namespace ttool::test {

namespace {

constexpr double kTipZ = 95.0;

void add_box(TriangleMesh& mesh, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const int base = static_cast<int>(mesh.vertices.size());
  for (int i = 0; i < 8; ++i)
    mesh.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh.faces.emplace_back(base + q[0], base + q[1], base + q[2]);
    mesh.faces.emplace_back(base + q[0], base + q[2], base + q[3]);
  }
}

void add_cylinder(TriangleMesh& mesh, double radius, double z0, double z1, int segments) {
  add_frustum(mesh, radius, radius, z0, z1, segments);
}

cv::Mat to_bgr(const render::RenderOutput& out) {
  cv::Mat image(out.height, out.width, CV_8UC3);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      const std::size_t i = 3 * (static_cast<std::size_t>(y) * out.width + x);
      cv::Vec3b& p = image.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) {
        const float v = render::srgb_encode(std::clamp(out.rgb[i + static_cast<std::size_t>(c)], 0.0f, 1.0f));
        p[2 - c] = static_cast<std::uint8_t>(std::lround(255.0f * v));
      }
    }
  }
  return image;
}

cv::Mat render_frame(bool occluded, const Pose& camera_from_model, const Camera& camera) {
  render::Scene scene;
  render::SceneObject tool;
  tool.mesh = std::make_shared<TriangleMesh>(spade_bit_mesh());
  tool.world_from_model = camera_from_model;
  tool.material = render::Diffuse{render::Rgb(0.75f, 0.55f, 0.15f), {}, {}, 0.3f, 0.5f};
  tool.instance_id = 1;
  scene.objects.push_back(tool);
  if (occluded) {
    // A plate 40 mm in front of the camera, wider than the tool's whole image.
    auto plate = std::make_shared<TriangleMesh>();
    add_box(*plate, {-60.0, -10.0, 40.0}, {60.0, 70.0, 42.0});
    render::SceneObject occluder;
    occluder.mesh = plate;
    occluder.material = render::Diffuse{render::Rgb(0.2f, 0.3f, 0.45f), {}, {}, 0.3f, 0.5f};
    scene.objects.push_back(occluder);
  }
  scene.environment.procedural_seed = 7;
  render::RenderOptions options;
  options.samples_per_pixel = 1;
  options.max_bounces = 1;
  return to_bgr(render::render_image(scene, camera, 11, options));
}

}  // namespace

void add_frustum(TriangleMesh& mesh, double r0, double r1, double z0, double z1, int segments) {
  const int base = static_cast<int>(mesh.vertices.size());
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * M_PI * i / segments;
    mesh.vertices.emplace_back(r0 * std::cos(a), r0 * std::sin(a), z0);
    mesh.vertices.emplace_back(r1 * std::cos(a), r1 * std::sin(a), z1);
  }
  const int c0 = static_cast<int>(mesh.vertices.size());
  mesh.vertices.emplace_back(0, 0, z0);
  mesh.vertices.emplace_back(0, 0, z1);
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    const int a0 = base + 2 * i, a1 = a0 + 1, b0 = base + 2 * j, b1 = b0 + 1;
    mesh.faces.emplace_back(a0, b0, b1);
    mesh.faces.emplace_back(a0, b1, a1);
    mesh.faces.emplace_back(c0, b0, a0);
    mesh.faces.emplace_back(c0 + 1, a1, b1);
  }
}

const TriangleMesh& spade_bit_mesh() {
  static const TriangleMesh mesh = [] {
    TriangleMesh m;
    add_cylinder(m, 4.0, 0.0, 60.0, 32);
    add_box(m, {-11.0, -1.2, 55.0}, {11.0, 1.2, kTipZ});
    return m;
  }();
  return mesh;
}

const track::ViewpointModel& spade_bit_model() {
  static const track::ViewpointModel model = [] {
    track::ViewpointModelOptions options;
    options.sphere_subdivisions = 4;
    options.image_size = 300;
    return track::build_viewpoint_model(spade_bit_mesh(), options);
  }();
  return model;
}

const Camera& tracking_camera() {
  static const Camera camera = [] {
    if (auto real = real_data_dir()) {
      const auto file = *real / "ttool/calibration_orange_A_1280_720_r.yml";
      if (std::filesystem::exists(file)) return read_opencv_camera_yaml(file);
    }
    return Camera::radial_tangential(1280, 720, 561.797, 561.460, 643.494, 344.306,
                                     {-0.247763, 0.0745897, 0.000200104, 0.000234762, -0.0105101});
  }();
  return camera;
}

Pose ground_truth_pose() {
  // Base 150 mm ahead and 40 mm below the optical axis; the axis leans away and to the right.
  const Eigen::Vector3d axis = Eigen::Vector3d(0.55, -0.2, 0.8).normalized();
  const Eigen::Vector3d x = axis.cross(Eigen::Vector3d::UnitY()).normalized();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = axis.cross(x);
  R.col(2) = axis;
  return make_pose(R, Eigen::Vector3d(-40.0, 45.0, 150.0), "the test pose");
}

cv::Mat render_tool_frame(const Pose& camera_from_model, const Camera& camera) {
  return render_frame(false, camera_from_model, camera);
}

const cv::Mat& clean_frame() {
  static const cv::Mat frame = render_frame(false, ground_truth_pose(), tracking_camera());
  return frame;
}

const cv::Mat& occluded_frame() {
  static const cv::Mat frame = render_frame(true, ground_truth_pose(), tracking_camera());
  return frame;
}

PoseError pose_error(const Pose& estimate, const Pose& truth) {
  const Eigen::Vector3d tip(0, 0, kTipZ), base(0, 0, 0);
  const Eigen::Vector3d a = estimate.linear().col(2), b = truth.linear().col(2);
  return {(estimate * tip - truth * tip).norm(), (estimate * base - truth * base).norm(),
          std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * 180.0 / M_PI};
}

Pose perturbed(const Pose& pose, double mm, double degrees, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
  const Eigen::Vector3d shift = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized() * mm;
  Pose out = pose;
  // Turn about the model's centre, as a user's rough pose is off.
  const Eigen::Vector3d centre = pose * Eigen::Vector3d(0, 0, 0.5 * kTipZ);
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(degrees * M_PI / 180.0, axis).toRotationMatrix();
  out.linear() = turn * pose.linear();
  out.translation() = turn * (pose.translation() - centre) + centre + shift;
  return out;
}

}  // namespace ttool::test
