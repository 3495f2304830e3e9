#pragma once
// The sparse viewpoint model of one tool (ICG/SRT3D family): the model is looked at offline from
// views on a geodesic sphere, and each view keeps a fixed number of contour points with their
// normals, so that at run time nothing is rendered. File format: docs/formats/tracker-model.md.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "ttool/core/triangle_mesh.hpp"

namespace ttool::track {

inline constexpr int kDepthOffsetCount = 4;

// One contour point of one view, in the model frame (mm).
struct ContourPoint {
  Eigen::Vector3f position;  // on the surface, where the view ray grazes it
  Eigen::Vector3f normal;    // unit, perpendicular to the view ray, pointing from the tool outwards
  // How far (mm, at the point's depth) the silhouette continues unbroken along the normal:
  // inwards through the tool, and outwards through the background before the tool is met again.
  // Lines longer than these would cross a second contour (thin bits, holes), so they are cut.
  float foreground_distance = 0.0f;
  float background_distance = 0.0f;
  // How much nearer to the view's camera than the contour point the surface comes within
  // (k + 1) · depth_offset_stride mm inwards along the normal, k = 0..3: what a depth camera
  // check needs to tell an occluder from the tool itself.
  std::array<float, kDepthOffsetCount> depth_offsets{};
};

struct View {
  Eigen::Vector3f direction;  // unit, model frame: from the model's centre towards the camera
  std::vector<ContourPoint> points;
};

struct ViewpointModelOptions {
  int sphere_subdivisions = 4;   // geodesic sphere from an icosahedron: 4 gives 2,562 views
  int points_per_view = 200;
  // Distance of the views' cameras from the model's centre; 0 picks max(250 mm, 1.5 × the
  // bounding radius). Contours are perspective contours from this distance.
  double sphere_radius_mm = 0.0;
  int image_size = 600;  // square silhouette images, the bounding sphere filling them
  double depth_offset_stride_mm = 2.0;
};

struct ViewpointModel {
  static constexpr std::uint32_t kFormatVersion = 1;

  Eigen::Vector3d centre_mm = Eigen::Vector3d::Zero();  // bounding-box centre, the views look at it
  double bounding_radius_mm = 0.0;
  double sphere_radius_mm = 0.0;
  double depth_offset_stride_mm = 0.0;
  int image_size = 0;
  int points_per_view = 0;
  std::string model_sha256;  // of the model file it was made from; empty when built from memory
  std::vector<View> views;

  // The view whose direction is closest to `direction_model` (unit, model frame).
  const View& closest_view(const Eigen::Vector3d& direction_model) const;
  // The view distance (ViewpointModelOptions::sphere_radius_mm) that suits a camera whose centre
  // is `camera_distance_mm` from the model's centre: that distance, but never closer than the
  // views can be (10 % outside the bounding sphere), rounded up to whole mm.
  double view_distance_for(double camera_distance_mm) const;
};

// Number of views a geodesic sphere of `subdivisions` has: 10 · 4^n + 2.
int geodesic_view_count(int subdivisions);
// The unit vertices of the icosahedron subdivided `subdivisions` times, in a fixed order.
std::vector<Eigen::Vector3d> geodesic_sphere(int subdivisions);

// Builds the model by rasterising the mesh's silhouette from every view (parallel over views,
// deterministic). Throws ttool::Error for an empty mesh or options out of range.
ViewpointModel build_viewpoint_model(const TriangleMesh& mesh, const ViewpointModelOptions& options = {});

// Binary file, little-endian, byte-identical for identical models; written atomically.
std::string to_tracker_model_bytes(const ViewpointModel& model);
ViewpointModel tracker_model_from_bytes(const std::string& bytes, const std::string& source);
void write_tracker_model(const ViewpointModel& model, const std::filesystem::path& path);
ViewpointModel read_tracker_model(const std::filesystem::path& path);

}  // namespace ttool::track
