// Page-seen support. The table test decides from colour alone, and a tool can have the table's
// colour: a grey blade seen against a grey table from a low view, a bright drill tip against a
// light one. The views that see the same point of space against the printed page decide it by the
// print instead: a voxel that several views see breaking the print, and fewer than
// `prior_min_vetoes` see the print through, may hold the object, so a ray through it may not reach
// the table. Coarse cells are tested on their whole footprint first (distance transforms), so the
// fine voxels are only visited near the object.
#include <tbb/parallel_for.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "ttool/mesh/silhouette.hpp"
#include "voxel_grid.hpp"

namespace ttool::mesh {

namespace {

// Each coarse cell holds kRefine^3 fine voxels.
constexpr int kRefine = 4;

cv::Mat distance_to_nearest(const cv::Mat& target) {
  cv::Mat distance;
  cv::distanceTransform(target == 0, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  return distance;
}

}  // namespace

std::vector<cv::Mat> object_support(const std::vector<ViewEvidence>& views, const CaptureVolume& volume,
                                    const SilhouetteOptions& options) {
  if (views.empty() || volume.box_mm.isEmpty() || options.support_min_views <= 0) return {};
  const double fine_mm = std::max(options.support_voxel_mm, 0.5);
  const VoxelGrid coarse = grid_over(volume.box_mm, kRefine * fine_mm);
  VoxelGrid fine;
  fine.size = fine_mm;
  fine.nx = coarse.nx * kRefine;
  fine.ny = coarse.ny * kRefine;
  fine.nz = coarse.nz * kRefine;
  fine.origin = coarse.origin - 0.5 * (kRefine - 1) * fine_mm * Eigen::Vector3d::Ones();

  // Per view: how far (px) each pixel is from the nearest one that is not board, and from the
  // nearest object pixel. A coarse cell whose footprint is all board is vetoed by the view; one
  // whose footprint holds no object pixel gets no support from it, and neither can its voxels.
  std::vector<cv::Mat> to_non_board(views.size()), to_object(views.size());
  tbb::parallel_for(std::size_t{0}, views.size(), [&](std::size_t v) {
    const cv::Mat& verdicts = views[v].verdicts;
    to_non_board[v] = distance_to_nearest((verdicts != kBoard) & (verdicts != kShadow));
    to_object[v] = distance_to_nearest(verdicts == kObject);
  });

  std::vector<std::uint8_t> supported(fine.count(), 0);
  tbb::parallel_for(0, coarse.nz, [&](int k) {
    for (int j = 0; j < coarse.ny; ++j) {
      for (int i = 0; i < coarse.nx; ++i) {
        const Eigen::Vector3d p = coarse.centre(i, j, k);
        int vetoes = 0, possible = 0;
        for (std::size_t v = 0; v < views.size() && vetoes < options.prior_min_vetoes; ++v) {
          const auto pixel = pixel_in_view(views[v], p);
          if (!pixel) continue;
          const double reach = footprint_px(*views[v].camera, coarse.size, pixel->depth) + 1.0;
          if (to_non_board[v].at<float>(pixel->v, pixel->u) > reach) ++vetoes;
          if (to_object[v].at<float>(pixel->v, pixel->u) <= reach) ++possible;
        }
        if (vetoes >= options.prior_min_vetoes || possible < options.support_min_views) continue;
        for (int c = 0; c < kRefine * kRefine * kRefine; ++c) {
          const int fi = i * kRefine + c % kRefine, fj = j * kRefine + (c / kRefine) % kRefine,
                    fk = k * kRefine + c / (kRefine * kRefine);
          const Eigen::Vector3d q = fine.centre(fi, fj, fk);
          if (!volume.box_mm.contains(q)) continue;
          int fine_vetoes = 0, breaking = 0;
          for (std::size_t v = 0; v < views.size() && fine_vetoes < options.prior_min_vetoes; ++v) {
            const auto pixel = pixel_in_view(views[v], q);
            if (!pixel) continue;
            const std::uint8_t verdict = views[v].verdicts.at<std::uint8_t>(pixel->v, pixel->u);
            if (verdict == kBoard || verdict == kShadow) ++fine_vetoes;
            if (verdict == kObject) ++breaking;
          }
          if (fine_vetoes < options.prior_min_vetoes && breaking >= options.support_min_views) {
            supported[fine.index(fi, fj, fk)] = 1;
          }
        }
      }
    }
  });
  return project_voxels(fine, supported, views, 0.0);
}

}  // namespace ttool::mesh
