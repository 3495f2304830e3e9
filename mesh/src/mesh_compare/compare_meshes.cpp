// Chamfer, Hausdorff, length and diameter of a scanned model against its ground truth, after a
// point-to-plane ICP from identity (docs/wrap.md).
#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "closest_point.hpp"
#include "surface_samples.hpp"
#include "ttool/core/error.hpp"
#include "ttool/mesh/canonical_frame.hpp"
#include "ttool/mesh/mesh_compare.hpp"

namespace ttool::mesh {

namespace {

using compare_detail::MeshClosestPoint;

constexpr int kIcpSamples = 4000;
// Pairs farther than this many median distances are outliers (e.g. the scan's cut at the stand).
constexpr double kIcpRejectPerMedian = 3.0;
constexpr double kIcpConverged = 1e-9;

bool kept(const Eigen::Vector3d& p, const CompareOptions& o) {
  return !o.clip || o.clip_normal.dot(p) >= o.clip_offset_mm;
}

Eigen::Isometry3d icp(const std::vector<Eigen::Vector3d>& scanned_samples, const MeshClosestPoint& truth,
                      const CompareOptions& o, int* iterations_used) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector3d> points, normals;
  std::vector<double> residuals, distances;
  int iteration = 0;
  for (; iteration < o.icp_iterations; ++iteration) {
    points.clear();
    normals.clear();
    residuals.clear();
    distances.clear();
    for (const auto& s : scanned_samples) {
      const Eigen::Vector3d p = T * s;
      if (!kept(p, o)) continue;
      const auto c = truth.closest(p);
      points.push_back(p);
      normals.push_back(c.normal);
      residuals.push_back((p - c.point).dot(c.normal));
      distances.push_back(c.distance);
    }
    if (points.size() < 6) break;
    std::vector<double> sorted = distances;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double limit = std::max(kIcpRejectPerMedian * sorted[sorted.size() / 2], 1e-6);
    Eigen::Matrix<double, 6, 6> JtJ = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> Jtr = Eigen::Matrix<double, 6, 1>::Zero();
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (distances[i] > limit) continue;
      Eigen::Matrix<double, 6, 1> J;
      J << points[i].cross(normals[i]), normals[i];
      JtJ += J * J.transpose();
      Jtr += J * residuals[i];
    }
    // The roll of a round tool is barely constrained: a little damping keeps the step small there.
    JtJ.diagonal().array() += 1e-9 * JtJ.trace() + 1e-12;
    const Eigen::Matrix<double, 6, 1> step = -JtJ.ldlt().solve(Jtr);
    if (!step.allFinite()) break;
    const Eigen::Vector3d omega = step.head<3>();
    Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
    if (omega.norm() > 0.0) delta.linear() = Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix();
    delta.translation() = step.tail<3>();
    T = delta * T;
    if (step.norm() < kIcpConverged) {
      ++iteration;
      break;
    }
  }
  *iterations_used = iteration;
  return T;
}

struct OneSided {
  double mean = 0.0;
  double max = 0.0;
};

OneSided distances_to(const std::vector<Eigen::Vector3d>& samples, const MeshClosestPoint& target,
                      const CompareOptions& o, const char* which) {
  OneSided d;
  std::size_t n = 0;
  for (const auto& p : samples) {
    if (!kept(p, o)) continue;
    const double distance = target.closest(p).distance;
    d.mean += distance;
    d.max = std::max(d.max, distance);
    ++n;
  }
  if (n == 0) {
    throw Error(fmt::format("mesh comparison: the clip plane keeps none of the {} surface; lower clip_offset_mm.", which));
  }
  d.mean /= static_cast<double>(n);
  return d;
}

struct Size {
  double length = 0.0;
  double diameter = 0.0;
};

Size measured_size(const TriangleMesh& mesh, const CompareOptions& o) {
  double z_lo = std::numeric_limits<double>::infinity(), z_hi = -z_lo;
  double x_lo = z_lo, x_hi = -z_lo;
  double radius = 0.0;
  for (const auto& v : mesh.vertices) {
    z_hi = std::max(z_hi, v.z());
    if (!kept(v, o)) continue;
    z_lo = std::min(z_lo, v.z());
    x_lo = std::min(x_lo, v.x());
    x_hi = std::max(x_hi, v.x());
    radius = std::max(radius, v.head<2>().norm());
  }
  switch (o.shape) {
    case ToolShape::disc: return {z_hi - z_lo, 2.0 * radius};
    case ToolShape::bar: return {z_hi, x_hi - x_lo};
    case ToolShape::bit: break;
  }
  return {z_hi, 2.0 * radius};
}

void check_mesh(const TriangleMesh& mesh, const char* which) {
  if (mesh.faces.empty()) throw Error(fmt::format("mesh comparison: the {} mesh has no faces; give a closed model.", which));
}

}  // namespace

MeshComparison compare_meshes(const TriangleMesh& scanned, const TriangleMesh& truth, const CompareOptions& options) {
  check_mesh(scanned, "scanned");
  check_mesh(truth, "ground-truth");
  if (options.samples < 100) {
    throw Error(fmt::format("mesh comparison: samples is {}; use at least 100 surface samples per mesh.", options.samples));
  }
  CompareOptions o = options;
  if (o.clip) {
    if (!(o.clip_normal.norm() > 0.0)) throw Error("mesh comparison: clip_normal is zero; give the kept side's normal.");
    const double n = o.clip_normal.norm();
    o.clip_normal /= n;
    o.clip_offset_mm /= n;
  }
  MeshComparison result;
  const MeshClosestPoint truth_surface(truth);
  if (o.align) {
    const auto icp_samples = compare_detail::sample_surface(scanned, kIcpSamples, o.seed ^ 0x1c9ULL);
    result.alignment = icp(icp_samples, truth_surface, o, &result.icp_iterations_used);
  }
  const TriangleMesh aligned = transformed_mesh(scanned, result.alignment);
  const MeshClosestPoint scanned_surface(aligned);
  const auto scanned_samples = compare_detail::sample_surface(aligned, o.samples, o.seed);
  const auto truth_samples = compare_detail::sample_surface(truth, o.samples, o.seed + 1);
  const OneSided s2t = distances_to(scanned_samples, truth_surface, o, "scanned");
  const OneSided t2s = distances_to(truth_samples, scanned_surface, o, "ground-truth");
  result.scanned_to_truth_mm = s2t.mean;
  result.truth_to_scanned_mm = t2s.mean;
  result.chamfer_mm = 0.5 * (s2t.mean + t2s.mean);
  result.hausdorff_mm = std::max(s2t.max, t2s.max);

  const Size s = measured_size(scanned, o);
  const Size t = measured_size(truth, o);
  result.scanned_length_mm = s.length;
  result.truth_length_mm = t.length;
  result.scanned_diameter_mm = s.diameter;
  result.truth_diameter_mm = t.diameter;
  result.length_error_mm = s.length - t.length;
  result.diameter_error_mm = s.diameter - t.diameter;
  return result;
}

}  // namespace ttool::mesh
