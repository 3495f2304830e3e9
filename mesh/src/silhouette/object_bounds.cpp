// The multi-view bound. Off the page a single photo cannot tell a tool from the table behind it,
// but another photo may see the board through the same point in space. So the capture volume is
// filled with voxels, and a voxel is emptied by every view that sees the print, unobstructed,
// across its whole footprint. What is left contains the object (and its stand); projected into a
// view, it bounds where the object can appear, on the page or off it.
#include <tbb/parallel_for.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "ttool/mesh/silhouette.hpp"

namespace ttool::mesh {

namespace {

struct VoxelGrid {
  Eigen::Vector3d origin;  // centre of voxel (0, 0, 0)
  double size = 0.0;
  int nx = 0, ny = 0, nz = 0;
  Eigen::Vector3d centre(int i, int j, int k) const { return origin + size * Eigen::Vector3d(i, j, k); }
};

VoxelGrid grid_over(const Eigen::AlignedBox3d& box, double size) {
  VoxelGrid grid;
  grid.size = size;
  const Eigen::Vector3d extent = box.sizes();
  grid.nx = std::max(1, static_cast<int>(std::ceil(extent.x() / size)));
  grid.ny = std::max(1, static_cast<int>(std::ceil(extent.y() / size)));
  grid.nz = std::max(1, static_cast<int>(std::ceil(extent.z() / size)));
  grid.origin = box.min() + 0.5 * Eigen::Vector3d::Constant(size);
  return grid;
}

// Image radius (px) of a voxel's bounding sphere at depth z: the pinhole part; barrel distortion
// only shrinks it, so this errs towards keeping voxels.
double footprint_px(const Camera& camera, double size, double z) {
  return std::max(camera.fx(), camera.fy()) * 0.5 * std::sqrt(3.0) * size / z;
}

}  // namespace

std::vector<cv::Mat> object_bounds(const std::vector<ViewEvidence>& views, const CaptureVolume& volume,
                                   const SilhouetteOptions& options) {
  std::vector<cv::Mat> bounds;
  if (views.empty() || volume.box_mm.isEmpty()) return bounds;
  const VoxelGrid grid = grid_over(volume.box_mm, std::max(options.prior_voxel_mm, 0.5));
  // Distance (px) from every board pixel to the nearest pixel that is not board: a voxel whose
  // footprint fits inside that distance is seen through to the print.
  std::vector<cv::Mat> clear;
  for (const ViewEvidence& view : views) {
    cv::Mat distance;
    cv::distanceTransform((view.verdicts == kBoard) | (view.verdicts == kTable) | (view.verdicts == kShadow), distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    clear.push_back(distance);
  }
  const std::size_t layer = static_cast<std::size_t>(grid.nx) * grid.ny;
  std::vector<std::uint8_t> kept(layer * grid.nz, 0);
  tbb::parallel_for(0, grid.nz, [&](int k) {
    for (int j = 0; j < grid.ny; ++j) {
      for (int i = 0; i < grid.nx; ++i) {
        const Eigen::Vector3d p = grid.centre(i, j, k);
        int vetoes = 0;
        for (std::size_t v = 0; v < views.size() && vetoes < options.prior_min_vetoes; ++v) {
          const Eigen::Vector3d p_cam = views[v].camera_from_world * p;
          if (p_cam.z() <= 0.0) continue;
          const auto pixel = views[v].camera->project(p_cam);
          if (!pixel) continue;
          const int u = static_cast<int>(std::lround(pixel->x()));
          const int w = static_cast<int>(std::lround(pixel->y()));
          if (u < 0 || w < 0 || u >= clear[v].cols || w >= clear[v].rows) continue;
          if (clear[v].at<float>(w, u) > footprint_px(*views[v].camera, grid.size, p_cam.z()) + 1.0) ++vetoes;
        }
        if (vetoes < options.prior_min_vetoes) kept[static_cast<std::size_t>(k) * layer + static_cast<std::size_t>(j) * grid.nx + i] = 1;
      }
    }
  });

  // Everything stands on the board: survivors not connected to the layer next to the board are
  // space no view could clear (high up, far off the page), not an object.
  std::vector<std::uint8_t> grounded(kept.size(), 0);
  std::vector<std::size_t> stack;
  for (std::size_t index = static_cast<std::size_t>(grid.nz - 1) * layer; index < kept.size(); ++index) {
    if (kept[index]) {
      grounded[index] = 1;
      stack.push_back(index);
    }
  }
  while (!stack.empty()) {
    const std::size_t index = stack.back();
    stack.pop_back();
    const int k = static_cast<int>(index / layer);
    const int j = static_cast<int>((index % layer) / grid.nx);
    const int i = static_cast<int>(index % grid.nx);
    for (int dk = -1; dk <= 1; ++dk) {
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          const int kk = k + dk, jj = j + dj, ii = i + di;
          if (kk < 0 || jj < 0 || ii < 0 || kk >= grid.nz || jj >= grid.ny || ii >= grid.nx) continue;
          const std::size_t next = static_cast<std::size_t>(kk) * layer + static_cast<std::size_t>(jj) * grid.nx + ii;
          if (kept[next] && !grounded[next]) {
            grounded[next] = 1;
            stack.push_back(next);
          }
        }
      }
    }
  }
  kept.swap(grounded);

  bounds.resize(views.size());
  tbb::parallel_for(std::size_t{0}, views.size(), [&](std::size_t v) {
    const Camera& camera = *views[v].camera;
    cv::Mat bound = cv::Mat::zeros(camera.height(), camera.width(), CV_8UC1);
    for (int k = 0; k < grid.nz; ++k) {
      for (int j = 0; j < grid.ny; ++j) {
        for (int i = 0; i < grid.nx; ++i) {
          if (!kept[static_cast<std::size_t>(k) * layer + static_cast<std::size_t>(j) * grid.nx + i]) continue;
          const Eigen::Vector3d p_cam = views[v].camera_from_world * grid.centre(i, j, k);
          if (p_cam.z() <= 0.0) continue;
          const auto pixel = camera.project(p_cam);
          if (!pixel) continue;
          const double radius = footprint_px(camera, grid.size, p_cam.z()) + options.prior_margin_px;
          if (pixel->x() < -radius || pixel->y() < -radius || pixel->x() > camera.width() + radius ||
              pixel->y() > camera.height() + radius) {
            continue;
          }
          cv::circle(bound, cv::Point(static_cast<int>(std::lround(pixel->x())), static_cast<int>(std::lround(pixel->y()))),
                     static_cast<int>(std::ceil(radius)), cv::Scalar(255), cv::FILLED);
        }
      }
    }
    bounds[v] = bound;
  });
  return bounds;
}

}  // namespace ttool::mesh
