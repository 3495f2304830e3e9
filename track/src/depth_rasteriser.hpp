#pragma once
// A z-buffer rasteriser for silhouettes and depth of a mesh seen by an ideal pinhole camera.
#include <Eigen/Core>
#include <vector>

namespace ttool::track {

struct PinholeView {
  int size = 0;           // square image, size × size pixels
  double focal = 0.0;     // pixels
  double centre = 0.0;    // principal point on both axes
};

// Depth (mm along z) of the nearest surface through each pixel centre, row-major; +inf where the
// mesh is not hit. Both faces of every triangle count. Vertices are in the view's camera frame
// and must all lie in front of it (z > 0).
std::vector<float> rasterise_depth(const std::vector<Eigen::Vector3d>& vertices_camera,
                                   const std::vector<Eigen::Vector3i>& faces, const PinholeView& view);

}  // namespace ttool::track
