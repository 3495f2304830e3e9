#pragma once
#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "ttool/core/triangle_mesh.hpp"
#include "ttool/mesh/mesh_qa.hpp"

namespace ttool::mesh {

// CGAL's alpha wrap turned into a tracker-ready model: wrap, pull the wrap back onto the input
// (offset compensation), isotropic remeshing, decimation to a triangle budget, then QA.
// Method, automatic choices and measured figures: docs/wrap.md.
struct WrapOptions {
  // Radius of the ball that carves the wrap: gaps in the input smaller than it are bridged and
  // concavities narrower than 2 alpha are filled. 0 = 2.5 x the mean 6-neighbour point spacing
  // (points) or 2 x the median edge length, at most 1/50 of the bounding-box diagonal (soups).
  double alpha_mm = 0.0;
  // Distance at which the wrap surface lies outside the input. 0 = alpha / 30 (CGAL's default).
  double offset_mm = 0.0;
  // Move every wrap vertex inward along its normal onto the input (soups: the closest triangle's
  // plane; points: a quadric fitted to the 16 nearest points), at most 2 offsets, keeping the
  // surface free of folds and self-intersections (docs/wrap.md).
  bool compensate_offset = true;
  std::size_t max_triangles = 20000;  // the tracker's budget
  // Isotropic remeshing edge length. 0 = the larger of alpha / 2 and the edge length that gives
  // about twice max_triangles, so that the decimation has room to keep the sharp features.
  double target_edge_mm = 0.0;
};

struct WrapReport {
  double alpha_mm = 0.0;
  double offset_mm = 0.0;
  bool offset_compensated = false;
  // Mean distance from the final mesh's vertices to the input (the closest triangle, or the
  // points' local quadric); compare with offset_mm to see what the compensation gave.
  double mean_offset_after_mm = 0.0;
  double input_spacing_mm = 0.0;  // the point spacing (points) or median edge (soups) the automatic alpha used
  std::size_t triangles_wrapped = 0;
  std::size_t triangles_final = 0;
  MeshQADetails qa;
  std::vector<std::string> problems;  // one sentence per QA problem, or per fall-back taken
  double seconds = 0.0;
};

// Points (millimetres) -> watertight, 2-manifold, self-intersection-free, outward mesh within the
// budget. Throws ttool::Error (one sentence) on too few points, a bad option, or a result that
// fails QA even after the fall-backs.
TriangleMesh wrap_watertight(const std::vector<Eigen::Vector3d>& points, const WrapOptions& options,
                             WrapReport* report = nullptr);
// Same for an existing, possibly broken or non-manifold triangle soup (a scanner mesh, a fused.ply,
// a marching-cubes surface).
TriangleMesh wrap_watertight(const TriangleMesh& soup, const WrapOptions& options, WrapReport* report = nullptr);

}  // namespace ttool::mesh
