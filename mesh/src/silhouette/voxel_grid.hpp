// The coarse voxel grids the multi-view steps reason on (the bound, the page-seen support): a
// regular grid over the capture volume, the image size of a voxel, and the projection of a set of
// voxels back into every view.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <vector>

#include "ttool/mesh/silhouette.hpp"

namespace ttool::mesh {

struct VoxelGrid {
  Eigen::Vector3d origin;  // centre of voxel (0, 0, 0)
  double size = 0.0;
  int nx = 0, ny = 0, nz = 0;
  Eigen::Vector3d centre(int i, int j, int k) const { return origin + size * Eigen::Vector3d(i, j, k); }
  std::size_t layer() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
  std::size_t count() const { return layer() * static_cast<std::size_t>(nz); }
  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(k) * layer() + static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) +
           static_cast<std::size_t>(i);
  }
};

VoxelGrid grid_over(const Eigen::AlignedBox3d& box, double size);

// Image radius (px) of a voxel's bounding sphere at depth z: the pinhole part; barrel distortion
// only shrinks it, so this errs towards covering more.
double footprint_px(const Camera& camera, double size, double z);

// Where a point falls in a view: its pixel (rounded) and depth, if in front of the camera and
// inside the image.
struct ViewPixel {
  int u = 0, v = 0;
  double depth = 0.0;
};
std::optional<ViewPixel> pixel_in_view(const ViewEvidence& view, const Eigen::Vector3d& point);

// Per view, the pixels covered by the voxels with `kept[index] != 0`, each drawn as a disc of its
// footprint + `margin_px` (CV_8UC1, 255).
std::vector<cv::Mat> project_voxels(const VoxelGrid& grid, const std::vector<std::uint8_t>& kept,
                                    const std::vector<ViewEvidence>& views, double margin_px);

}  // namespace ttool::mesh
