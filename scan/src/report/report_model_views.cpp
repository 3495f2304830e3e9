#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <opencv2/imgproc.hpp>

#include "ttool/core/error.hpp"
#include "ttool/render/image_output.hpp"
#include "ttool/render/render.hpp"
#include "ttool/scan/scan_report.hpp"

namespace ttool::scan::report {

namespace {

struct ViewSpec {
  const char* name;
  const char* up_name;
  Eigen::Vector3d toward_camera;  // model frame, from the model's centre to the camera
  Eigen::Vector3d up;             // model frame, what points up in the image
};

// Side views keep +z (the tool axis, from the shank to the tip) up, as the tool stands in the stand;
// the two end views keep +y up.
const ViewSpec kViews[] = {
    {"+x", "+z", Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()},
    {"-x", "+z", -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()},
    {"+y", "+z", Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()},
    {"-y", "+z", -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()},
    {"+z", "+y", Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY()},
    {"-z", "+y", -Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY()},
};

constexpr float kBackground = 0.62f;  // uniform environment: the light grey behind the model
constexpr float kKeyRadiance = 6.0f;  // about 0.45 of reflected radiance at normal incidence, on 0.3 of ambient
constexpr double kFill = 0.86;        // the model's larger extent covers this fraction of the image

// Camera → model for a camera at `centre` looking at `target` with `up` up in the image.
Eigen::Isometry3d look_at(const Eigen::Vector3d& centre, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d z = (target - centre).normalized();
  const Eigen::Vector3d y = (-up + z * up.dot(z)).normalized();  // image down
  const Eigen::Vector3d x = y.cross(z);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(1) = y;
  pose.linear().col(2) = z;
  pose.translation() = centre;
  return pose;
}

// A square area light of side `size` centred at `centre`, facing `target`.
void add_facing_light(render::Scene& scene, const Eigen::Vector3d& centre, const Eigen::Vector3d& target, double size,
                      float radiance) {
  const Eigen::Vector3d n = (target - centre).normalized();
  const Eigen::Vector3d helper = std::abs(n.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d u = helper.cross(n).normalized() * size;
  const Eigen::Vector3d v = n.cross(u).normalized() * size;  // u × v points along n
  scene.add_area_light(centre - 0.5 * u - 0.5 * v, u, v, render::Rgb(radiance, radiance, radiance));
}

}  // namespace

std::vector<ModelView> render_model_views(const TriangleMesh& model, int size_px, int samples_per_pixel) {
  if (model.faces.empty()) return {};
  if (size_px < 32 || samples_per_pixel < 1) {
    throw Error(fmt::format("report: model renders of {} px with {} samples per pixel are too small; use at least 32 px "
                            "and 1 sample.",
                            size_px, samples_per_pixel));
  }
  Eigen::AlignedBox3d box;
  for (const auto& v : model.vertices) box.extend(v);
  const Eigen::Vector3d centre = box.center();
  const double radius = std::max(1e-3, 0.5 * box.diagonal().norm());

  auto mesh = std::make_shared<const TriangleMesh>(model);
  render::RenderOptions options;
  options.samples_per_pixel = samples_per_pixel;
  options.max_bounces = 3;  // a grey diffuse model needs no long paths
  options.russian_roulette_from = 2;

  std::vector<ModelView> views;
  for (const ViewSpec& spec : kViews) {
    // Far away with a long lens: nearly orthographic, so the six views compare like drawings.
    const double distance = 8.0 * radius;
    const Eigen::Vector3d eye = centre + spec.toward_camera * distance;
    const Eigen::Isometry3d model_from_camera = look_at(eye, centre, spec.up);
    const Eigen::Isometry3d camera_from_model = model_from_camera.inverse();
    double extent = 1e-9;  // the largest |x/z|, |y/z| of the model in this camera
    for (const auto& v : model.vertices) {
      const Eigen::Vector3d p = camera_from_model * v;
      extent = std::max({extent, std::abs(p.x() / p.z()), std::abs(p.y() / p.z())});
    }
    const double f = kFill * 0.5 * size_px / extent;
    const double c = 0.5 * (size_px - 1);
    const Camera camera = Camera::pinhole(size_px, size_px, f, f, c, c);

    render::Scene scene;
    auto environment = std::make_shared<render::Image>(8, 4);
    std::fill(environment->rgb.begin(), environment->rgb.end(), kBackground);
    scene.environment.image = environment;
    scene.world_from_camera = model_from_camera;
    render::SceneObject object;
    object.mesh = mesh;
    render::Diffuse grey;
    grey.albedo = render::Rgb(0.5f, 0.51f, 0.53f);
    grey.specular = 0.0f;  // pure Lambert: a glossy layer only adds noise at a few samples per pixel
    object.material = grey;
    object.instance_id = 1;
    scene.objects.push_back(object);
    // The key light sits above and to the left of the camera, as in a product photo.
    const Eigen::Vector3d right = model_from_camera.linear().col(0), up = -model_from_camera.linear().col(1);
    add_facing_light(scene, centre + (spec.toward_camera * 0.8 + up * 0.6 - right * 0.5).normalized() * 4.0 * radius,
                     centre, 2.5 * radius, kKeyRadiance);

    const render::RenderOutput out = render::render_image(scene, camera, 1, options);
    const std::vector<std::uint8_t> rgb = render::to_srgb8(out, render::ToneMapping{0.0f, render::ToneCurve::clip});
    cv::Mat image(size_px, size_px, CV_8UC3);
    std::copy(rgb.begin(), rgb.end(), image.data);
    cv::cvtColor(image, image, cv::COLOR_RGB2BGR);
    views.push_back({spec.name, fmt::format("from {} ({} up)", spec.name, spec.up_name), image});
  }
  return views;
}

}  // namespace ttool::scan::report
