#pragma once
// The part of a ground-truth model a scan can show: the model cut by a plane and closed with a
// flat cap, so that its silhouettes can be compared with a scan that misses what the stand hid.
// Scoring only (the benchmark); the cut section must be convex, as a shank's or a plate's is.
#include <Eigen/Geometry>

#include "ttool/core/triangle_mesh.hpp"

namespace ttool::bench {

// Keeps the part with normal . p >= offset_mm; the cap is a fan from the section's centroid.
TriangleMesh clip_with_cap(const TriangleMesh& mesh, const Eigen::Vector3d& normal, double offset_mm);

}  // namespace ttool::bench
