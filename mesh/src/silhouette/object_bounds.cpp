// The multi-view bound. Off the page a single photo cannot tell a tool from the table behind it,
// but another photo may see the board through the same point in space. So the capture volume is
// filled with voxels, and a voxel is emptied by every view that sees the print, unobstructed,
// across its whole footprint. What is left contains the object (and its stand); projected into a
// view, it bounds where the object can appear, on the page or off it.
#include <tbb/parallel_for.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>

#include "ttool/mesh/silhouette.hpp"
#include "voxel_grid.hpp"

namespace ttool::mesh {

std::vector<cv::Mat> object_bounds(const std::vector<ViewEvidence>& views, const CaptureVolume& volume,
                                   const SilhouetteOptions& options) {
  if (views.empty() || volume.box_mm.isEmpty()) return {};
  const VoxelGrid grid = grid_over(volume.box_mm, std::max(options.prior_voxel_mm, 0.5));
  // Distance (px) from every board pixel to the nearest pixel that is not board: a voxel whose
  // footprint fits inside that distance is seen through to the print.
  std::vector<cv::Mat> clear;
  for (const ViewEvidence& view : views) {
    cv::Mat distance;
    cv::distanceTransform((view.verdicts == kBoard) | (view.verdicts == kTable) | (view.verdicts == kShadow), distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    clear.push_back(distance);
  }
  const std::size_t layer = grid.layer();
  std::vector<std::uint8_t> kept(grid.count(), 0);
  tbb::parallel_for(0, grid.nz, [&](int k) {
    for (int j = 0; j < grid.ny; ++j) {
      for (int i = 0; i < grid.nx; ++i) {
        const Eigen::Vector3d p = grid.centre(i, j, k);
        int vetoes = 0;
        for (std::size_t v = 0; v < views.size() && vetoes < options.prior_min_vetoes; ++v) {
          const auto pixel = pixel_in_view(views[v], p);
          if (pixel && clear[v].at<float>(pixel->v, pixel->u) > footprint_px(*views[v].camera, grid.size, pixel->depth) + 1.0) {
            ++vetoes;
          }
        }
        if (vetoes < options.prior_min_vetoes) kept[grid.index(i, j, k)] = 1;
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
          const std::size_t next = grid.index(ii, jj, kk);
          if (kept[next] && !grounded[next]) {
            grounded[next] = 1;
            stack.push_back(next);
          }
        }
      }
    }
  }
  kept.swap(grounded);

  return project_voxels(grid, kept, views, options.prior_margin_px);
}

}  // namespace ttool::mesh
