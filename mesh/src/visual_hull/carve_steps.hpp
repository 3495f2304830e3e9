#pragma once
// The steps of carve_visual_hull, each in its own file: the octree refinement, the surface
// sampling at sub-voxel zero crossings, and the screening of views that disagree.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "hull_field.hpp"
#include "ttool/mesh/visual_hull.hpp"

namespace ttool::mesh::hull_detail {

// The finest grid: voxel-sized cells from `origin`, grouped 2^levels a side into root cells.
struct GridFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double voxel = 0.25;
  int levels = 3;                 // root cell = voxel · 2^levels
  Eigen::Vector3i root_cells = Eigen::Vector3i::Zero();
  int occupancy_level = 1;        // 0 = root cells, `levels` = voxels
  // The field changes by at most this many mm per mm (pixel distances scaled at depth, with
  // margin for lens distortion and depth changes), which bounds where the surface can be.
  double lipschitz = 1.5;

  double cell_mm(int level) const { return voxel * static_cast<double>(1 << (levels - level)); }
  Eigen::Vector3i cells(int level) const { return root_cells * (1 << level); }
  Eigen::Vector3d cell_centre(int level, const Eigen::Vector3i& c) const {
    return origin + cell_mm(level) * (c.cast<double>() + Eigen::Vector3d::Constant(0.5));
  }
  Eigen::Vector3d node(const Eigen::Vector3i& n) const { return origin + voxel * n.cast<double>(); }
};

struct OctreeResult {
  std::vector<Eigen::Vector3i> fine_cells;  // voxels the surface may cross, in a fixed order
  OccupancyGrid occupancy;
  std::size_t evaluations = 0;
};
OctreeResult refine_octree(const HullField& field, const GridFrame& frame);

struct SurfaceSamples {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;
  std::size_t evaluations = 0;
};
// One point per grid edge crossing the zero level, where the edge runs along the dominant axis of
// the normal (so the points are about one voxel apart), refined on the field itself.
SurfaceSamples sample_surface(const HullField& field, const GridFrame& frame, const std::vector<Eigen::Vector3i>& fine_cells);

struct ViewScreening {
  std::vector<int> kept;
  std::vector<int> dropped;
  std::vector<double> disagreement;  // per view: share of the consensus volume it carves
  std::size_t evaluations = 0;
};
// Views whose mask misses part of what the others see: pixels in the mask's notches and holes
// (inside its convex hull, outside the mask) whose ray meets the consensus of the other views
// (inside all but field.max_disagreeing() of them). A view is dropped when those pixels exceed
// `max_share` of its mask area; at most `max_dropped` views go, the worst first.
ViewScreening screen_views(const HullField& field, const Eigen::AlignedBox3d& bounds, double lipschitz, double min_step_mm,
                           double max_share, int max_dropped);

}  // namespace ttool::mesh::hull_detail
