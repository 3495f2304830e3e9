#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "carve_steps.hpp"
#include "ttool/core/error.hpp"

namespace ttool::mesh {

using namespace hull_detail;

namespace {

void check_inputs(const std::vector<HullView>& views, const HullOptions& options) {
  if (views.empty()) {
    throw Error("carve_visual_hull: no views were given; pass the registered images with their silhouette masks.");
  }
  for (std::size_t i = 0; i < views.size(); ++i) {
    const HullView& v = views[i];
    if (v.mask.empty() || v.mask.type() != CV_8UC1 || v.mask.cols != v.camera.width() || v.mask.rows != v.camera.height()) {
      throw Error(fmt::format("carve_visual_hull: the mask of view {} is {}x{} (OpenCV type {}) but its camera is {}x{}; give "
                              "a single-channel 8-bit mask of the camera's size.",
                              i, v.mask.cols, v.mask.rows, v.mask.type(), v.camera.width(), v.camera.height()));
    }
    if (!v.doubt.empty() && (v.doubt.type() != CV_8UC1 || v.doubt.size() != v.mask.size())) {
      throw Error(fmt::format("carve_visual_hull: the doubt map of view {} is {}x{} (OpenCV type {}) but its mask is "
                              "{}x{}; give a single-channel 8-bit map of the mask's size, or none.",
                              i, v.doubt.cols, v.doubt.rows, v.doubt.type(), v.mask.cols, v.mask.rows));
    }
    if (!v.camera_from_world.matrix().allFinite() || !std::isfinite(v.confidence)) {
      throw Error(fmt::format("carve_visual_hull: view {} has a non-finite pose or confidence; drop it or fix its camera.", i));
    }
  }
  const Eigen::AlignedBox3d& b = options.bounds_mm;
  if (b.isEmpty() || !b.min().allFinite() || !b.max().allFinite() || (b.sizes().array() <= 0.0).any()) {
    throw Error("HullOptions::bounds_mm is empty or not finite; give the carving region in the board frame in mm, e.g. "
                "x, y over the capture volume and z from the capture height up to -0.5 (just above the board).");
  }
  if (!(std::isfinite(options.voxel_mm) && options.voxel_mm > 0.0)) {
    throw Error(fmt::format("HullOptions::voxel_mm = {} is not a positive length; give the finest cell in mm, e.g. 0.25.",
                            options.voxel_mm));
  }
  const double cells = (b.sizes() / options.voxel_mm).maxCoeff();
  if (cells > 65536.0) {
    throw Error(fmt::format("HullOptions::voxel_mm = {} makes {:.0f} cells along the bounds; use a larger voxel or tighter "
                            "bounds (at most 65536 cells a side).",
                            options.voxel_mm, cells));
  }
  if (options.max_doubtful_disagreeing_views < -1) {
    throw Error(fmt::format("HullOptions::max_doubtful_disagreeing_views = {} is invalid; give -1 (ignore the doubt maps) "
                            "or a count >= 0.",
                            options.max_doubtful_disagreeing_views));
  }
  if (options.max_disagreeing_views < -1) {
    throw Error(fmt::format("HullOptions::max_disagreeing_views = {} is invalid; give -1 (automatic) or a count >= 0.",
                            options.max_disagreeing_views));
  }
}

int power_of_two_steps(double ratio) { return std::max(0, static_cast<int>(std::lround(std::log2(std::max(ratio, 1.0))))); }

GridFrame grid_frame(const HullOptions& options) {
  GridFrame frame;
  frame.origin = options.bounds_mm.min();
  frame.voxel = options.voxel_mm;
  frame.levels = std::min(power_of_two_steps(options.coarse_mm / options.voxel_mm), 10);
  const double root = frame.cell_mm(0);
  for (int a = 0; a < 3; ++a) {
    frame.root_cells[a] = std::max(1, static_cast<int>(std::ceil(options.bounds_mm.sizes()[a] / root - 1e-9)));
  }
  frame.occupancy_level = std::clamp(frame.levels - power_of_two_steps(options.occupancy_mm / options.voxel_mm), 0, frame.levels);
  return frame;
}

}  // namespace

Eigen::Vector3i OccupancyGrid::cell_of(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d c = (p - origin_mm) / cell_mm;
  return Eigen::Vector3i(static_cast<int>(std::floor(c.x())), static_cast<int>(std::floor(c.y())),
                         static_cast<int>(std::floor(c.z())));
}

std::size_t OccupancyGrid::count() const {
  return static_cast<std::size_t>(std::count_if(occupied.begin(), occupied.end(), [](std::uint8_t o) { return o != 0; }));
}

CarvedHull carve_visual_hull(const std::vector<HullView>& views, const HullOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  check_inputs(views, options);
  CarvedHull hull;
  CarveStats& stats = hull.stats;
  stats.views_given = static_cast<int>(views.size());
  stats.view_disagreement.assign(views.size(), 0.0);

  std::vector<int> usable;
  for (int i = 0; i < static_cast<int>(views.size()); ++i) {
    if (views[static_cast<std::size_t>(i)].confidence >= options.min_confidence) usable.push_back(i);
    else stats.dropped_views.push_back(i);
  }
  if (usable.size() < 2) {
    throw Error(fmt::format("carve_visual_hull: only {} of {} views reach HullOptions::min_confidence = {}; supply better "
                            "masks or lower min_confidence.",
                            usable.size(), views.size(), options.min_confidence));
  }

  const auto seconds_since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  const GridFrame frame = grid_frame(options);
  HullField field(views, counts_doubt(options));
  field.clip_to(options.bounds_mm);
  const auto seeing = [&](std::size_t used) {
    return options.min_views_seeing >= 0 ? options.min_views_seeing : std::max(2, static_cast<int>((used + 1) / 2));
  };

  int allowed = options.max_disagreeing_views;
  if (allowed < 0) {
    // Automatic: judge each view against the consensus of the others, then carve exactly.
    const int consensus_slack = usable.size() >= 5 ? std::max(1, static_cast<int>(usable.size()) / 10) : 0;
    if (consensus_slack > 0) {
      const auto screening_start = std::chrono::steady_clock::now();
      field.select(usable, consensus_slack, seeing(usable.size()));
      const ViewScreening screening = screen_views(field, options.bounds_mm, frame.lipschitz, 0.5 * frame.voxel,
                                                   options.max_mask_miss, static_cast<int>(usable.size()) / 4);
      stats.view_disagreement = screening.disagreement;
      stats.screening_rays = screening.evaluations;
      stats.dropped_views.insert(stats.dropped_views.end(), screening.dropped.begin(), screening.dropped.end());
      usable = screening.kept;
      stats.screening_seconds = seconds_since(screening_start);
    }
    allowed = 0;
  }
  std::sort(stats.dropped_views.begin(), stats.dropped_views.end());
  field.select(usable, allowed, seeing(usable.size()), options.max_doubtful_disagreeing_views);
  stats.views_used = static_cast<int>(usable.size());
  stats.disagreeing_views_allowed = allowed;

  const auto octree_start = std::chrono::steady_clock::now();
  OctreeResult octree = refine_octree(field, frame);
  stats.octree_seconds = seconds_since(octree_start);
  const auto surface_start = std::chrono::steady_clock::now();
  SurfaceSamples samples = sample_surface(field, frame, octree.fine_cells);
  stats.surface_seconds = seconds_since(surface_start);
  hull.points = std::move(samples.points);
  hull.normals = std::move(samples.normals);
  hull.occupancy = std::move(octree.occupancy);
  hull.voxel_mm = frame.voxel;
  stats.fine_cells = octree.fine_cells.size();
  stats.field_evaluations = octree.evaluations + samples.evaluations;
  stats.seconds = seconds_since(start);
  return hull;
}

}  // namespace ttool::mesh
