#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "ttool/core/error.hpp"
#include "ttool/render/blender_wide_view.hpp"

namespace ttool::render {
namespace {

constexpr double kMaxFieldDeg = 75.0;
constexpr int kMarginPx = 2;  // bilinear lookups and the antialiasing footprint stay inside

float bilinear(const std::vector<float>& rgb, int width, int height, double u, double v, int channel) {
  const double fu = std::clamp(u, 0.0, width - 1.0);
  const double fv = std::clamp(v, 0.0, height - 1.0);
  const int x0 = std::min(static_cast<int>(fu), std::max(width - 2, 0));
  const int y0 = std::min(static_cast<int>(fv), std::max(height - 2, 0));
  const int x1 = std::min(x0 + 1, width - 1);
  const int y1 = std::min(y0 + 1, height - 1);
  const double ax = fu - x0;
  const double ay = fv - y0;
  auto at = [&](int x, int y) { return rgb[(static_cast<std::size_t>(y) * width + x) * 3 + channel]; };
  return static_cast<float>((1 - ay) * ((1 - ax) * at(x0, y0) + ax * at(x1, y0)) +
                            ay * ((1 - ax) * at(x0, y1) + ax * at(x1, y1)));
}

}  // namespace

WidePinholeView wide_pinhole_view(const Camera& camera) {
  WidePinholeView view;
  if (camera.model() == CameraModel::Pinhole) {
    view.pinhole = camera;
    return view;
  }
  // The extent of every pixel corner's ray on the z = 1 plane covers each pixel's whole footprint.
  double x_min = std::numeric_limits<double>::infinity(), y_min = x_min;
  double x_max = -x_min, y_max = -x_min;
  const double min_cos = std::cos(kMaxFieldDeg * M_PI / 180.0);
  for (int y = 0; y <= camera.height(); ++y) {
    for (int x = 0; x <= camera.width(); ++x) {
      const auto ray = camera.unproject(Eigen::Vector2d(x - 0.5, y - 0.5));
      if (!ray) continue;
      if (ray->z() < min_cos) {
        throw Error("the " + std::string(to_string(camera.model())) + " camera sees more than " +
                    std::to_string(static_cast<int>(kMaxFieldDeg)) +
                    "° off axis, which the Blender backend cannot render as a pinhole view; render it with "
                    "--backend embree.");
      }
      x_min = std::min(x_min, ray->x() / ray->z());
      x_max = std::max(x_max, ray->x() / ray->z());
      y_min = std::min(y_min, ray->y() / ray->z());
      y_max = std::max(y_max, ray->y() / ray->z());
    }
  }
  if (!(x_min < x_max && y_min < y_max)) {
    throw Error("the camera has no valid pixel to render; check its distortion coefficients.");
  }
  const double fx = camera.fx();
  const double fy = camera.fy();
  const int width = static_cast<int>(std::ceil((x_max - x_min) * fx)) + 2 * kMarginPx;
  const int height = static_cast<int>(std::ceil((y_max - y_min) * fy)) + 2 * kMarginPx;
  view.pinhole = Camera::pinhole(width, height, fx, fy, kMarginPx - 0.5 - x_min * fx, kMarginPx - 0.5 - y_min * fy);
  view.is_identity = false;
  return view;
}

RenderOutput remap_wide_view(const Camera& camera, const WidePinholeView& view, const WideViewImages& images) {
  const Camera& wide = view.pinhole;
  const std::size_t wide_pixels = static_cast<std::size_t>(wide.width()) * wide.height();
  const std::size_t label_pixels = static_cast<std::size_t>(camera.width()) * camera.height();
  const RenderOutput& labels = images.labels;
  bool labels_complete = labels.width == camera.width() && labels.height == camera.height() &&
                         labels.instance_mask.size() == label_pixels && labels.depth_z.size() == label_pixels;
  for (const auto& [id, mask] : labels.full_masks) labels_complete = labels_complete && mask.size() == label_pixels;
  if (images.rgb.size() != 3 * wide_pixels || !labels_complete) {
    throw Error("the Blender images do not match the wide pinhole view they were rendered for; render the job again.");
  }
  RenderOutput out;
  out.width = camera.width();
  out.height = camera.height();
  const std::size_t pixels = static_cast<std::size_t>(out.width) * out.height;
  out.rgb.assign(3 * pixels, 0.0f);
  out.instance_mask.assign(pixels, 0);
  out.depth_z.assign(pixels, 0.0f);
  out.depth_ray.assign(pixels, 0.0f);
  out.valid.assign(pixels, 0);
  for (const auto& [id, mask] : labels.full_masks) out.full_masks[id].assign(pixels, 0);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * out.width + x;
      const auto ray = camera.unproject(Eigen::Vector2d(x, y));
      if (!ray) continue;
      out.valid[i] = 1;
      if (view.is_identity) {
        std::copy_n(images.rgb.begin() + 3 * i, 3, out.rgb.begin() + 3 * i);
      } else {
        const double u = wide.fx() * ray->x() / ray->z() + wide.cx();
        const double v = wide.fy() * ray->y() / ray->z() + wide.cy();
        for (int c = 0; c < 3; ++c) out.rgb[3 * i + c] = bilinear(images.rgb, wide.width(), wide.height(), u, v, c);
      }
      out.instance_mask[i] = labels.instance_mask[i];
      out.depth_z[i] = labels.depth_z[i];
      out.depth_ray[i] = static_cast<float>(out.depth_z[i] / ray->z());
      for (const auto& [id, mask] : labels.full_masks) out.full_masks[id][i] = mask[i];
    }
  }
  return out;
}

}  // namespace ttool::render
