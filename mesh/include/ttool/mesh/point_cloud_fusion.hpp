#pragma once
// Dense points (a COLMAP fused.ply from a machine with CUDA, or a scanner's PLY) merged into the
// isolated hull points: the cloud sees concavities no silhouette can, the hull keeps the cloud's
// background and board points out. Format and rules: docs/carving.md.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <filesystem>
#include <vector>

#include "ttool/mesh/isolate.hpp"

namespace ttool::mesh {

struct PointCloud {
  std::vector<Eigen::Vector3d> points;   // mm after unit_scale
  std::vector<Eigen::Vector3d> normals;  // unit, one per point, or empty when the file has none
};

// Reads the `vertex` element of a PLY file (ascii or binary_little_endian; x, y, z and optional
// nx, ny, nz of any scalar type; other properties and elements are skipped). `unit_scale`
// multiplies the coordinates, e.g. 1000 for a file in metres. Throws ttool::Error naming the file
// for a missing file, another format (binary_big_endian), no x/y/z, or a truncated body.
PointCloud read_point_cloud_ply(const std::filesystem::path& file, double unit_scale = 1.0);

struct FusionOptions {
  Eigen::Isometry3d world_from_cloud = Eigen::Isometry3d::Identity();  // cloud frame (mm) → board frame
  double max_outside_mm = 1.0;    // a cloud point may lie this far outside the tool's region and still count
  double normal_radius_mm = 1.5;  // neighbourhood for estimating normals the file lacks
};

struct FusionStats {
  std::size_t cloud_points = 0;
  std::size_t kept = 0;               // merged: inside the tool's region, above the cut, with a normal
  std::size_t normals_estimated = 0;  // of the kept points
};

// The tool's points followed by the cloud points that fall in its region (above the stand cut,
// within max_outside_mm of its cells), with outward normals.
IsolatedTool fuse_point_cloud(const IsolatedTool& tool, const PointCloud& cloud, const FusionOptions& options,
                              FusionStats* stats = nullptr);

}  // namespace ttool::mesh
