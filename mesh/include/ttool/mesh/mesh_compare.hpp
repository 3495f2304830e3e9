#pragma once
#include <Eigen/Geometry>
#include <cstdint>

#include "ttool/core/camera.hpp"
#include "ttool/core/triangle_mesh.hpp"
#include "ttool/mesh/canonical_frame.hpp"

namespace ttool::mesh {

// Scoring of a scanned model against its ground truth, for the benchmark only: the ground truth
// is never an input of the scan. Definitions and sampling: docs/wrap.md.

struct CompareOptions {
  ToolShape shape = ToolShape::bit;  // how length and diameter are measured
  bool align = true;                 // ICP from identity (both meshes are in the canonical frame)
  int icp_iterations = 40;
  // Keep only the part both models can show: surface points p (in the truth's frame, the scanned
  // ones after alignment) with clip_normal . p >= clip_offset_mm. For a bit standing in a block,
  // clip_normal = +z and clip_offset_mm = hidden length + a margin of about 1 mm, so that the
  // scan's flat cut at the top of the block is not compared with the truth's shank.
  bool clip = false;
  Eigen::Vector3d clip_normal = Eigen::Vector3d::UnitZ();
  double clip_offset_mm = 0.0;
  int samples = 20000;  // area-uniform surface samples per mesh for the distances
  std::uint64_t seed = 1;
};

struct MeshComparison {
  double chamfer_mm = 0.0;           // symmetric mean: (scanned_to_truth + truth_to_scanned) / 2
  double hausdorff_mm = 0.0;         // the larger of the two one-sided maxima over the samples
  double scanned_to_truth_mm = 0.0;  // mean distance of the scanned samples to the truth's surface
  double truth_to_scanned_mm = 0.0;
  // Scanned minus truth, each measured on the unaligned mesh as given (both canonical), the
  // diameter on the kept half-space only. Bits: length = the tip's z, diameter = 2 x the largest
  // distance from the z axis. Discs: length = the z extent (thickness), diameter = 2 x the
  // largest distance from the z axis. Bars: length = the largest z, diameter = the x extent.
  double length_error_mm = 0.0;
  double diameter_error_mm = 0.0;
  double scanned_length_mm = 0.0, truth_length_mm = 0.0;
  double scanned_diameter_mm = 0.0, truth_diameter_mm = 0.0;
  Eigen::Isometry3d alignment = Eigen::Isometry3d::Identity();  // truth_from_scanned, found by ICP
  int icp_iterations_used = 0;
};

// Throws ttool::Error when a mesh has no faces or the clip keeps none of a mesh's surface.
MeshComparison compare_meshes(const TriangleMesh& scanned, const TriangleMesh& truth, const CompareOptions& options);

struct SilhouetteIoU {
  double mean = 0.0;
  double min = 0.0;
  int views = 0;
};

// Silhouette IoU of two meshes (same frame) over `views` random views of `camera`: the tracker's
// viewpoint sphere (any direction and roll about the line of sight, uniform on SO(3)) at distances
// uniform in [D, 1.6 D], D = max(250 mm, 1.5 x bounding radius, the distance at which the bounding
// sphere fills 90 % of the shorter half field of view), the centre shifted at random while the
// bounding sphere stays in the image. Silhouettes are rasterised exactly at pixel centres from
// the projected vertices (docs/wrap.md). Throws ttool::Error when views < 1 or a mesh is empty.
SilhouetteIoU silhouette_iou(const TriangleMesh& a, const TriangleMesh& b, const Camera& camera, int views,
                             std::uint64_t seed);

}  // namespace ttool::mesh
