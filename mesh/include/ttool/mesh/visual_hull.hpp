#pragma once
// Visual-hull carving: the volume whose projection lies inside every silhouette, from metric
// cameras in the board frame (mm, z into the board, so the tool stands at z < 0). The hull is the
// zero level of a robust field over the views, refined coarse-to-fine, and its surface is sampled
// at sub-voxel zero crossings. Method and figures: docs/carving.md.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "ttool/core/camera.hpp"

namespace ttool::mesh {

struct HullView {
  Camera camera;
  Eigen::Isometry3d camera_from_world = Eigen::Isometry3d::Identity();
  cv::Mat mask;             // CV_8UC1, non-zero = inside the silhouette; same size as the camera
  double confidence = 1.0;  // from the silhouette stage, 0 … 1
  // Optional CV_8UC1 of the mask's size, non-zero = background that only its colour puts there
  // (Silhouette::doubt). A view outside its mask there counts towards
  // HullOptions::max_doubtful_disagreeing_views only.
  cv::Mat doubt;
};

struct HullOptions {
  // The region to carve, board frame, mm. Start just above the board plane (e.g. z <= -0.5) so
  // the board itself is never in the hull; the hull is closed where it meets these faces.
  Eigen::AlignedBox3d bounds_mm;
  double voxel_mm = 0.25;   // finest cell
  double coarse_mm = 2.0;   // the first level of the octree (rounded to voxel_mm · 2^k)
  double occupancy_mm = 1.0;  // cell of CarvedHull::occupancy (rounded to voxel_mm · 2^k, at most coarse)
  // A point stays when it projects outside at most this many silhouettes. -1 = automatic: views
  // whose mask disagrees with the consensus of the others (10 % of the views may disagree) are
  // dropped, then the remaining views carve exactly (no disagreement allowed).
  int max_disagreeing_views = -1;
  // A point also stays when more views exclude it, as long as at most `max_disagreeing_views` of
  // them exclude it outside their doubtful pixels (HullView::doubt) and at most this many exclude
  // it at all. -1 = the same as max_disagreeing_views (the doubt maps are ignored).
  int max_doubtful_disagreeing_views = -1;
  // Automatic mode: a view is dropped when the pixels its mask misses (holes and bites inside its
  // outline) that the other views see as solid exceed this share of its mask area.
  double max_mask_miss = 0.01;
  double min_confidence = 0.2;  // views below are not used
  // A point must project into at least this many images to be kept (others are unconstrained);
  // -1 = half the views used.
  int min_views_seeing = -1;
};

// Whether `options` count doubtful exclusions apart (max_doubtful_disagreeing_views above the rank
// that carves, which is 0 after the automatic screening): only then are doubt maps worth making.
inline bool counts_doubt(const HullOptions& options) {
  return options.max_doubtful_disagreeing_views > std::max(0, options.max_disagreeing_views);
}

// Cells of a regular grid over the carved region, x fastest, then y, then z.
struct OccupancyGrid {
  Eigen::Vector3d origin_mm = Eigen::Vector3d::Zero();  // the outer corner of cell (0, 0, 0)
  double cell_mm = 0.0;
  Eigen::Vector3i size = Eigen::Vector3i::Zero();
  std::vector<std::uint8_t> occupied;  // 1 = inside the hull at the cell centre

  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) + static_cast<std::size_t>(size.x()) *
                                             (static_cast<std::size_t>(j) + static_cast<std::size_t>(size.y()) * k);
  }
  bool contains_cell(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < size.x() && j < size.y() && k < size.z();
  }
  bool at(int i, int j, int k) const { return contains_cell(i, j, k) && occupied[index(i, j, k)] != 0; }
  Eigen::Vector3d centre(int i, int j, int k) const {
    return origin_mm + cell_mm * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
  }
  // The cell holding `p` (may lie outside the grid: check with contains_cell).
  Eigen::Vector3i cell_of(const Eigen::Vector3d& p) const;
  std::size_t count() const;
};

struct CarveStats {
  std::size_t field_evaluations = 0;   // points where the field was evaluated, all levels
  std::size_t fine_cells = 0;          // finest cells near the surface
  int views_given = 0;
  int views_used = 0;
  std::vector<int> dropped_views;      // indices into the input, low confidence or disagreeing
  std::vector<double> view_disagreement;  // per input view: share of its mask area missing what the others see
  std::size_t screening_rays = 0;
  int disagreeing_views_allowed = 0;   // in the final carve
  double seconds = 0.0;            // all of it; the phases follow
  double screening_seconds = 0.0;
  double octree_seconds = 0.0;
  double surface_seconds = 0.0;
};

struct CarvedHull {
  std::vector<Eigen::Vector3d> points;   // sub-voxel surface points, mm, board frame, about voxel-spaced
  std::vector<Eigen::Vector3d> normals;  // outward unit normals, one per point
  OccupancyGrid occupancy;
  double voxel_mm = 0.0;
  CarveStats stats;
};

// Throws ttool::Error for empty or inconsistent inputs (no views, a mask of the wrong size or
// type, empty bounds, a non-positive voxel), naming the option or the view.
CarvedHull carve_visual_hull(const std::vector<HullView>& views, const HullOptions& options);

}  // namespace ttool::mesh
