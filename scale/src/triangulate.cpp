#include "ttool/scale/triangulate.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

namespace ttool::scale {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct PosedView {
  const Camera* camera;
  Eigen::Matrix3d R;  // world to camera
  Eigen::Vector3d t;
  Eigen::Vector3d centre;
};

struct Ray {
  int view;
  Eigen::Vector2d pixel;
  Eigen::Vector3d origin;     // camera centre, world
  Eigen::Vector3d direction;  // unit, world
};

double widest_angle_deg(const std::vector<Ray>& rays) {
  double min_cos = 1.0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    for (std::size_t j = i + 1; j < rays.size(); ++j) min_cos = std::min(min_cos, rays[i].direction.dot(rays[j].direction));
  }
  return std::acos(std::clamp(min_cos, -1.0, 1.0)) * 180.0 / kPi;
}

// The point closest to all rays in the least-squares sense (the midpoint for two rays).
std::optional<Eigen::Vector3d> linear_point(const std::vector<Ray>& rays) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const Ray& r : rays) {
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - r.direction * r.direction.transpose();
    A += P;
    b += P * r.origin;
  }
  Eigen::FullPivLU<Eigen::Matrix3d> lu(A);
  if (lu.rank() < 3) return std::nullopt;
  return lu.solve(b);
}

struct Residuals {
  bool valid = true;
  Eigen::VectorXd r;
  Eigen::MatrixXd J;  // 2n x 3
  double cost() const { return r.squaredNorm(); }
};

Residuals evaluate(const std::vector<PosedView>& views, const std::vector<Ray>& rays, const Eigen::Vector3d& X) {
  Residuals out;
  const auto n = static_cast<Eigen::Index>(rays.size());
  out.r.resize(2 * n);
  out.J.resize(2 * n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const PosedView& v = views[static_cast<std::size_t>(rays[static_cast<std::size_t>(i)].view)];
    const auto projection = v.camera->project_with_jacobian(v.R * X + v.t);
    if (!projection) {
      out.valid = false;
      return out;
    }
    out.r.segment<2>(2 * i) = projection->pixel - rays[static_cast<std::size_t>(i)].pixel;
    out.J.block<2, 3>(2 * i, 0) = projection->jacobian * v.R;
  }
  return out;
}

// Levenberg–Marquardt on the reprojection error; nullopt when the point leaves every camera's field.
std::optional<Residuals> refine(const std::vector<PosedView>& views, const std::vector<Ray>& rays, Eigen::Vector3d& X,
                                int max_iterations) {
  Residuals current = evaluate(views, rays, X);
  if (!current.valid) return std::nullopt;
  double lambda = 1e-3;
  for (int it = 0; it < max_iterations; ++it) {
    const Eigen::Matrix3d H = current.J.transpose() * current.J;
    const Eigen::Vector3d g = current.J.transpose() * current.r;
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      Eigen::Matrix3d damped = H;
      damped.diagonal() *= 1.0 + lambda;
      const Eigen::Vector3d step = -damped.ldlt().solve(g);
      const Eigen::Vector3d candidate = X + step;
      Residuals next = evaluate(views, rays, candidate);
      if (next.valid && next.cost() <= current.cost()) {
        const bool converged = step.norm() <= 1e-12 * (X.norm() + 1e-12) || current.cost() - next.cost() < 1e-14;
        X = candidate;
        current = std::move(next);
        lambda = std::max(lambda / 10.0, 1e-12);
        improved = true;
        if (converged) return current;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) break;
  }
  return current;
}

struct Solved {
  Triangulation triangulation;
  std::vector<double> residuals_px;  // every kept observation's reprojection error
};

// Triangulates every id with reprojection gate `gate_px`.
Solved solve_all(const std::vector<PosedView>& posed, const std::map<int, std::vector<Ray>>& all_rays,
                 const TriangulationOptions& options, double gate_px) {
  Solved solved;
  Triangulation& out = solved.triangulation;
  out.gate_px = gate_px;
  out.ids_observed = static_cast<int>(all_rays.size());
  double pooled_sum = 0.0;
  for (const auto& [id, observed_rays] : all_rays) {
    std::vector<Ray> rays = observed_rays;
    if (static_cast<int>(rays.size()) < std::max(2, options.min_views)) {
      ++out.ids_single_view;
      continue;
    }
    const int seen = static_cast<int>(rays.size());
    std::optional<Residuals> solution;
    Eigen::Vector3d X;
    bool narrow = false;
    while (static_cast<int>(rays.size()) >= std::max(2, options.min_views)) {
      if (widest_angle_deg(rays) < options.min_ray_angle_deg) {
        narrow = true;
        break;
      }
      const auto start = linear_point(rays);
      if (!start) break;
      X = *start;
      solution = refine(posed, rays, X, options.max_iterations);
      if (!solution) break;
      // Drop the single worst observation above the gate and solve again: one gross outlier
      // drags the solution and makes good observations look bad too.
      Eigen::Index worst = 0;
      double worst_px = -1.0;
      for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(rays.size()); ++i) {
        const double e = solution->r.segment<2>(2 * i).norm();
        if (e > worst_px) {
          worst_px = e;
          worst = i;
        }
      }
      if (worst_px <= gate_px) break;
      rays.erase(rays.begin() + worst);
      solution.reset();
    }
    if (!solution) {
      ++(narrow ? out.ids_narrow : out.ids_gated);
      continue;
    }
    TriangulatedPoint p;
    p.id = id;
    p.position = X;
    const Eigen::Matrix3d H = solution->J.transpose() * solution->J;
    p.covariance_per_px2 = H.inverse();
    p.views_used = static_cast<int>(rays.size());
    p.views_rejected = seen - p.views_used;
    p.sum_squared_px = solution->cost();
    p.rms_px = std::sqrt(p.sum_squared_px / p.views_used);
    p.ray_angle_deg = widest_angle_deg(rays);
    pooled_sum += p.sum_squared_px;
    out.pooled_dof += 2 * p.views_used - 3;
    for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(rays.size()); ++i) {
      solved.residuals_px.push_back(solution->r.segment<2>(2 * i).norm());
    }
    out.points.push_back(p);
  }
  out.pooled_sigma_px = out.pooled_dof > 0 ? std::sqrt(pooled_sum / out.pooled_dof) : 0.0;
  return solved;
}

}  // namespace

Triangulation triangulate(const std::vector<View>& views, const TriangulationOptions& options) {
  std::vector<PosedView> posed;
  for (const View& v : views) {
    PosedView p{&v.camera, v.world_to_camera.linear(), v.world_to_camera.translation(), Eigen::Vector3d::Zero()};
    p.centre = -p.R.transpose() * p.t;
    posed.push_back(p);
  }
  // Rays by id; an id seen twice in one view keeps neither, since nothing tells which is right.
  std::map<int, std::vector<Ray>> rays_by_id;
  for (std::size_t vi = 0; vi < views.size(); ++vi) {
    std::map<int, int> count;
    for (const CornerObservation& o : views[vi].observations) ++count[o.corner_id];
    for (const CornerObservation& o : views[vi].observations) {
      if (count[o.corner_id] != 1) continue;
      const auto ray = views[vi].camera.unproject(o.pixel);
      if (!ray) continue;
      rays_by_id[o.corner_id].push_back(
          {static_cast<int>(vi), o.pixel, posed[vi].centre, (posed[vi].R.transpose() * *ray).normalized()});
    }
  }
  Solved first = solve_all(posed, rays_by_id, options, options.max_reprojection_px);
  if (options.adaptive_gate_sigmas > 0.0 && !first.residuals_px.empty()) {
    // The robust sigma of one pixel coordinate from the median observation residual (for a 2D
    // Gaussian the residual norm's median is 1.1774 sigma).
    std::vector<double> residuals = first.residuals_px;
    std::nth_element(residuals.begin(), residuals.begin() + static_cast<std::ptrdiff_t>(residuals.size() / 2),
                     residuals.end());
    const double sigma = residuals[residuals.size() / 2] / 1.1774;
    const double gate = std::clamp(options.adaptive_gate_sigmas * sigma, options.min_gate_px, options.max_reprojection_px);
    if (gate < options.max_reprojection_px) return solve_all(posed, rays_by_id, options, gate).triangulation;
  }
  return first.triangulation;
}

std::vector<CornerObservation> marker_centre_observations(const View& view) {
  std::map<int, std::array<std::optional<Eigen::Vector2d>, 4>> quads;
  for (const CornerObservation& o : view.observations) {
    if (!is_marker_corner_id(o.corner_id)) continue;
    const int offset = o.corner_id - kMarkerCornerIdBase;
    quads[offset / 4][offset % 4] = o.pixel;
  }
  std::vector<CornerObservation> out;
  for (const auto& [marker, quad] : quads) {
    std::array<Eigen::Vector2d, 4> plane;  // undistorted normalised coordinates
    bool complete = true;
    for (int k = 0; k < 4 && complete; ++k) {
      const auto ray = quad[k] ? view.camera.unproject(*quad[k]) : std::nullopt;
      complete = ray && ray->z() > 1e-9;
      if (complete) plane[k] = ray->head<2>() / ray->z();
    }
    if (!complete) continue;
    // p0 + a (p2 - p0) = p1 + b (p3 - p1)
    Eigen::Matrix2d A;
    A.col(0) = plane[2] - plane[0];
    A.col(1) = plane[1] - plane[3];
    if (std::abs(A.determinant()) < 1e-15) continue;
    const Eigen::Vector2d ab = A.partialPivLu().solve(plane[1] - plane[0]);
    const Eigen::Vector2d centre = plane[0] + ab.x() * (plane[2] - plane[0]);
    const auto pixel = view.camera.project(Eigen::Vector3d(centre.x(), centre.y(), 1.0));
    if (pixel) out.push_back({marker_centre_id(marker), *pixel});
  }
  return out;
}

}  // namespace ttool::scale
