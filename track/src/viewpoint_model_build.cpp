// Builds the sparse viewpoint model: every view's silhouette is rasterised, its contour traced
// with OpenCV, and a fixed number of points spread evenly along the contour's length.
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "depth_rasteriser.hpp"
#include "ttool/core/error.hpp"
#include "ttool/track/viewpoint_model.hpp"

namespace ttool::track {

namespace {

// Longest walk along a normal, in view pixels; beyond it a line never reaches.
constexpr int kMaxWalkPixels = 400;
// Half-width of the contour stretch whose chord gives the tangent: smooths the pixel staircase.
constexpr int kTangentHalfSpan = 3;

struct ViewFrame {
  Eigen::Matrix3d model_from_camera;  // columns: the view camera's x, y, z axes in the model frame
  Eigen::Vector3d camera_position;    // model frame
};

ViewFrame view_frame(const Eigen::Vector3d& direction, const Eigen::Vector3d& centre, double radius) {
  const Eigen::Vector3d z = -direction;
  const Eigen::Vector3d up = std::abs(z.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d x = z.cross(up).normalized();
  const Eigen::Vector3d y = z.cross(x);
  ViewFrame frame;
  frame.model_from_camera.col(0) = x;
  frame.model_from_camera.col(1) = y;
  frame.model_from_camera.col(2) = z;
  frame.camera_position = centre + radius * direction;
  return frame;
}

int round_to_int(double v) { return static_cast<int>(std::floor(v + 0.5)); }

// The view's silhouette: the whole image, of which only the rasterised window can hold the tool.
class Silhouette {
 public:
  Silhouette(DepthWindow window, int size) : w_(std::move(window)), size_(size) {}
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < size_ && y < size_; }
  bool foreground(int x, int y) const {
    const int wx = x - w_.x0, wy = y - w_.y0;
    return wx >= 0 && wy >= 0 && wx < w_.width && wy < w_.height && std::isfinite(window_at(wx, wy));
  }
  float at(int x, int y) const { return window_at(x - w_.x0, y - w_.y0); }
  // The window's mask; contours traced in it are offset by origin() into view pixels.
  cv::Mat window_mask() const {
    cv::Mat m(w_.height, w_.width, CV_8U);
    for (int y = 0; y < w_.height; ++y) {
      auto* row = m.ptr<std::uint8_t>(y);
      const float* depth = w_.depth.data() + static_cast<std::size_t>(y) * w_.width;
      for (int x = 0; x < w_.width; ++x) row[x] = std::isfinite(depth[x]) ? 255 : 0;
    }
    return m;
  }
  cv::Point origin() const { return {w_.x0, w_.y0}; }
  bool empty() const { return w_.width == 0 || w_.height == 0; }

  // Pixels walked from `p` along `direction` while the silhouette keeps `want_foreground`.
  int run_length(const Eigen::Vector2d& p, const Eigen::Vector2d& direction, bool want_foreground) const {
    for (int step = 1; step <= kMaxWalkPixels; ++step) {
      const Eigen::Vector2d q = p + step * direction;
      const int x = round_to_int(q.x()), y = round_to_int(q.y());
      if (!inside(x, y)) return want_foreground ? step - 1 : kMaxWalkPixels;  // open background
      // Past the window only background remains, up to the image border and beyond.
      if (!want_foreground && !in_window(x, y) && leaving_window(x, y, direction)) return kMaxWalkPixels;
      if (foreground(x, y) != want_foreground) return step - 1;
    }
    return kMaxWalkPixels;
  }

  // The nearest surface depth over the pixels 0..s along `direction` from `p`, for each s of
  // `ends` (ascending), in one walk.
  template <std::size_t N>
  std::array<float, N> nearest_depths(const Eigen::Vector2d& p, const Eigen::Vector2d& direction,
                                      const std::array<int, N>& ends) const {
    std::array<float, N> out{};
    float nearest = std::numeric_limits<float>::infinity();
    int step = 0;
    for (std::size_t k = 0; k < N; ++k) {
      for (; step <= ends[k]; ++step) {
        const Eigen::Vector2d q = p + step * direction;
        const int x = round_to_int(q.x()), y = round_to_int(q.y());
        if (foreground(x, y)) nearest = std::min(nearest, at(x, y));
      }
      out[k] = nearest;
    }
    return out;
  }

 private:
  bool in_window(int x, int y) const {
    return x >= w_.x0 && y >= w_.y0 && x < w_.x0 + w_.width && y < w_.y0 + w_.height;
  }
  // Outside the window and heading away from it on an axis it lies beyond.
  bool leaving_window(int x, int y, const Eigen::Vector2d& d) const {
    return (x < w_.x0 && d.x() <= 0.0) || (x >= w_.x0 + w_.width && d.x() >= 0.0) || (y < w_.y0 && d.y() <= 0.0) ||
           (y >= w_.y0 + w_.height && d.y() >= 0.0);
  }
  float window_at(int wx, int wy) const { return w_.depth[static_cast<std::size_t>(wy) * w_.width + wx]; }
  DepthWindow w_;
  int size_;
};

View build_view(const TriangleMesh& mesh, const FacePlanes& planes, FaceCulling culling, const Eigen::Vector3d& direction,
                const ViewpointModel& model, const ViewpointModelOptions& options) {
  const ViewFrame frame = view_frame(direction, model.centre_mm, model.sphere_radius_mm);
  std::vector<Eigen::Vector3d> vertices(mesh.vertices.size());
  const Eigen::Matrix3d camera_from_model = frame.model_from_camera.transpose();
  for (std::size_t i = 0; i < vertices.size(); ++i) vertices[i] = camera_from_model * (mesh.vertices[i] - frame.camera_position);

  PinholeView pinhole;
  pinhole.size = options.image_size;
  pinhole.centre = 0.5 * (options.image_size - 1);
  // The bounding sphere's tangent cone fills the image with a 4 % margin.
  const double half_angle = std::asin(std::min(0.999, model.bounding_radius_mm / model.sphere_radius_mm));
  pinhole.focal = 0.48 * options.image_size / std::tan(half_angle);
  const std::vector<std::uint8_t> draw = faces_to_draw(planes, culling, frame.camera_position);
  const Silhouette silhouette(rasterise_depth(vertices, mesh.faces, pinhole, &draw), options.image_size);

  View view;
  view.direction = direction.cast<float>();
  if (silhouette.empty()) return view;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(silhouette.window_mask(), contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE, silhouette.origin());
  // Arc length along all contours, one after another, so points spread evenly over all of them:
  // arc[c][i] is where point i of contour c starts.
  std::vector<std::vector<double>> arc(contours.size());
  double total = 0.0;
  for (std::size_t c = 0; c < contours.size(); ++c) {
    const auto& contour = contours[c];
    arc[c].resize(contour.size());
    for (std::size_t i = 0; i < contour.size(); ++i) {
      arc[c][i] = total;
      const cv::Point d = contour[(i + 1) % contour.size()] - contour[i];
      total += std::sqrt(static_cast<double>(d.x * d.x + d.y * d.y));
    }
  }
  if (total <= 0.0) return view;  // the model is not seen from here (cannot happen for a closed mesh)
  view.points.reserve(static_cast<std::size_t>(options.points_per_view));
  std::size_t c = 0;
  for (int k = 0; k < options.points_per_view; ++k) {
    const double s = (k + 0.5) * total / options.points_per_view;
    // s grows with k, so the contour holding it only moves forwards.
    while (c + 1 < contours.size() && arc[c + 1].front() <= s) ++c;
    const auto& contour = contours[c];
    const std::size_t i = static_cast<std::size_t>(std::upper_bound(arc[c].begin(), arc[c].end(), s) - arc[c].begin()) - 1;
    const auto n = static_cast<long>(contour.size());
    const cv::Point ahead = contour[static_cast<std::size_t>((static_cast<long>(i) + kTangentHalfSpan) % n)];
    const cv::Point behind = contour[static_cast<std::size_t>(((static_cast<long>(i) - kTangentHalfSpan) % n + n) % n)];
    Eigen::Vector2d tangent(ahead.x - behind.x, ahead.y - behind.y);
    if (tangent.norm() < 1e-9) tangent = {1.0, 0.0};
    tangent.normalize();
    Eigen::Vector2d normal(tangent.y(), -tangent.x());
    const Eigen::Vector2d pixel(contour[i].x, contour[i].y);
    // Outwards is where the silhouette ends sooner.
    int inwards = silhouette.run_length(pixel, -normal, true);
    const int along = silhouette.run_length(pixel, normal, true);
    if (along > inwards) {
      normal = -normal;
      inwards = along;
    }

    const float z = silhouette.at(contour[i].x, contour[i].y);
    // The contour runs between the boundary pixel and its background neighbour.
    const Eigen::Vector2d edge = pixel + 0.5 * normal;
    const double mm_per_pixel = z / pinhole.focal;
    const Eigen::Vector3d p_cam((edge.x() - pinhole.centre) * mm_per_pixel, (edge.y() - pinhole.centre) * mm_per_pixel, z);
    Eigen::Vector3d n_cam(normal.x(), normal.y(), 0.0);
    const Eigen::Vector3d ray = p_cam.normalized();
    n_cam = (n_cam - n_cam.dot(ray) * ray).normalized();

    ContourPoint point;
    point.position = (frame.camera_position + frame.model_from_camera * p_cam).cast<float>();
    point.normal = (frame.model_from_camera * n_cam).cast<float>();
    point.foreground_distance = static_cast<float>((inwards + 1) * mm_per_pixel);
    point.background_distance = static_cast<float>(silhouette.run_length(pixel, normal, false) * mm_per_pixel);
    std::array<int, kDepthOffsetCount> ends{};
    for (int j = 0; j < kDepthOffsetCount; ++j)
      ends[static_cast<std::size_t>(j)] = static_cast<int>(std::lround((j + 1) * options.depth_offset_stride_mm / mm_per_pixel));
    const auto nearest = silhouette.nearest_depths(pixel, -normal, ends);
    for (std::size_t j = 0; j < ends.size(); ++j) point.depth_offsets[j] = std::max(0.0f, z - nearest[j]);
    view.points.push_back(point);
  }
  return view;
}

void check_options(const ViewpointModelOptions& o) {
  if (o.sphere_subdivisions < 0 || o.sphere_subdivisions > 6)
    throw Error("Tracker model option sphere_subdivisions must be 0 to 6 (4 gives 2,562 views).");
  if (o.points_per_view < 8 || o.points_per_view > 10000) throw Error("Tracker model option points_per_view must be 8 to 10000.");
  if (o.image_size < 64 || o.image_size > 8192) throw Error("Tracker model option image_size must be 64 to 8192 pixels.");
  if (!(o.sphere_radius_mm >= 0.0) || !std::isfinite(o.sphere_radius_mm))
    throw Error("Tracker model option sphere_radius_mm must be 0 (automatic) or a positive distance in mm.");
  if (!(o.depth_offset_stride_mm > 0.0) || !std::isfinite(o.depth_offset_stride_mm))
    throw Error("Tracker model option depth_offset_stride_mm must be a positive distance in mm.");
}

}  // namespace

ViewpointModel build_viewpoint_model(const TriangleMesh& mesh, const ViewpointModelOptions& options) {
  check_options(options);
  if (mesh.vertices.empty() || mesh.faces.empty()) throw Error("The tracker model needs a mesh with faces; this one is empty.");
  Eigen::Vector3d lo = mesh.vertices.front(), hi = mesh.vertices.front();
  for (const auto& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  ViewpointModel model;
  model.centre_mm = 0.5 * (lo + hi);
  for (const auto& v : mesh.vertices) model.bounding_radius_mm = std::max(model.bounding_radius_mm, (v - model.centre_mm).norm());
  if (!(model.bounding_radius_mm > 0.0)) throw Error("The tracker model needs a mesh of non-zero size; all its vertices coincide.");
  model.sphere_radius_mm = options.sphere_radius_mm > 0.0 ? options.sphere_radius_mm : std::max(250.0, 1.5 * model.bounding_radius_mm);
  if (model.sphere_radius_mm <= 1.05 * model.bounding_radius_mm)
    throw Error("Tracker model option sphere_radius_mm must exceed the model's bounding radius by 5 %; pick a larger distance.");
  model.depth_offset_stride_mm = options.depth_offset_stride_mm;
  model.image_size = options.image_size;
  model.points_per_view = options.points_per_view;

  const FaceCulling culling = culling_for(mesh);
  const FacePlanes planes = face_planes(mesh);
  const std::vector<Eigen::Vector3d> directions = geodesic_sphere(options.sphere_subdivisions);
  model.views.resize(directions.size());
  tbb::parallel_for(std::size_t{0}, directions.size(),
                    [&](std::size_t i) { model.views[i] = build_view(mesh, planes, culling, directions[i], model, options); });
  return model;
}

double ViewpointModel::view_distance_for(double camera_distance_mm) const {
  return std::ceil(std::max(camera_distance_mm, 1.1 * bounding_radius_mm));
}

const View& ViewpointModel::closest_view(const Eigen::Vector3d& direction_model) const {
  if (views.empty()) throw Error("The tracker model has no views; rebuild it with `ttool library prepare-tracker`.");
  const Eigen::Vector3f d = direction_model.cast<float>();
  std::size_t best = 0;
  float best_dot = -2.0f;
  for (std::size_t i = 0; i < views.size(); ++i) {
    const float dot = views[i].direction.dot(d);
    if (dot > best_dot) {
      best_dot = dot;
      best = i;
    }
  }
  return views[best];
}

}  // namespace ttool::track
