#pragma once
// Analytic solids for the wrap tests: a point sample of the surface at a given spacing, the
// exact signed distance (negative inside), the volume and the bounding box.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace ttool::test {

struct AnalyticShape {
  std::string name;
  std::vector<Eigen::Vector3d> points;
  std::function<double(const Eigen::Vector3d&)> signed_distance;
  double volume = 0.0;
  Eigen::Vector3d bbox_min, bbox_max;
};

// Samples of [0, length] at about `spacing`, both ends included (sharp rims get points).
inline std::vector<double> steps(double length, double spacing) {
  const int n = std::max(1, static_cast<int>(std::ceil(length / spacing)));
  std::vector<double> t;
  for (int i = 0; i <= n; ++i) t.push_back(length * i / n);
  return t;
}

// Capped cylinder about z from z0 to z1: exact distance to the solid's surface.
inline double capped_cylinder_distance(const Eigen::Vector3d& p, double r, double z0, double z1) {
  const double dr = p.head<2>().norm() - r;
  const double dz = std::abs(p.z() - 0.5 * (z0 + z1)) - 0.5 * (z1 - z0);
  return std::min(std::max(dr, dz), 0.0) + Eigen::Vector2d(std::max(dr, 0.0), std::max(dz, 0.0)).norm();
}

inline double box_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& half) {
  const Eigen::Vector3d q = p.cwiseAbs() - half;
  return std::min(q.maxCoeff(), 0.0) + q.cwiseMax(0.0).norm();
}

inline AnalyticShape sphere_shape(double r, double spacing) {
  AnalyticShape s{"sphere", {}, [r](const Eigen::Vector3d& p) { return p.norm() - r; }, 4.0 / 3.0 * M_PI * r * r * r,
                  Eigen::Vector3d::Constant(-r), Eigen::Vector3d::Constant(r)};
  // Fibonacci lattice: nearly uniform spacing.
  const int n = static_cast<int>(std::ceil(4.0 * M_PI * r * r / (spacing * spacing)));
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    const double rho = std::sqrt(1.0 - z * z);
    s.points.emplace_back(r * rho * std::cos(golden * i), r * rho * std::sin(golden * i), r * z);
  }
  return s;
}

// A drill shank: the cylinder r, 0 <= z <= h, with a flat at x = r - flat_depth along its length.
inline AnalyticShape flatted_cylinder_shape(double r, double h, double flat_depth, double spacing) {
  const double xf = r - flat_depth;
  const double half_angle = std::acos(xf / r);  // the flat spans |theta| < half_angle
  const double segment = r * r * (half_angle - std::sin(half_angle) * std::cos(half_angle));
  AnalyticShape s{"flatted cylinder", {},
                  [r, h, xf](const Eigen::Vector3d& p) {
                    const double cylinder = capped_cylinder_distance(p, r, 0.0, h);
                    const double flat = p.x() - xf;
                    if (cylinder <= 0.0 && flat <= 0.0) return std::max(cylinder, flat);
                    // Outside the convex solid: Dykstra's alternating projections converge to the
                    // closest point of the intersection.
                    auto onto_cylinder = [r, h](Eigen::Vector3d q) {
                      const double rho = q.head<2>().norm();
                      if (rho > r) q.head<2>() *= r / rho;
                      q.z() = std::clamp(q.z(), 0.0, h);
                      return q;
                    };
                    Eigen::Vector3d x = p, pc = Eigen::Vector3d::Zero(), ph = Eigen::Vector3d::Zero();
                    for (int i = 0; i < 200; ++i) {
                      const Eigen::Vector3d y = onto_cylinder(x + pc);
                      pc = x + pc - y;
                      Eigen::Vector3d z = y + ph;
                      z.x() = std::min(z.x(), xf);
                      ph = y + ph - z;
                      x = z;
                    }
                    return (p - x).norm();
                  },
                  (M_PI * r * r - segment) * h, Eigen::Vector3d(-r, -r, 0.0), Eigen::Vector3d(xf, r, h)};
  for (double z : steps(h, spacing)) {
    for (double a : steps(2.0 * M_PI - 2.0 * half_angle, spacing / r)) {
      const double theta = half_angle + a;
      s.points.emplace_back(r * std::cos(theta), r * std::sin(theta), z);
    }
    const double y_half = std::sqrt(r * r - xf * xf);
    for (double y : steps(2.0 * y_half, spacing)) s.points.emplace_back(xf, y - y_half, z);
  }
  for (double x : steps(r + xf, spacing)) {
    for (double y : steps(2.0 * r, spacing)) {
      const Eigen::Vector2d q(x - r, y - r);
      if (q.norm() > r) continue;
      s.points.emplace_back(q.x(), q.y(), 0.0);
      s.points.emplace_back(q.x(), q.y(), h);
    }
  }
  return s;
}

// A saw-blade-like plate: radius r, thickness t, mid-plane z = 0.
inline AnalyticShape disc_shape(double r, double t, double spacing) {
  AnalyticShape s{"thin disc", {},
                  [r, t](const Eigen::Vector3d& p) { return capped_cylinder_distance(p, r, -0.5 * t, 0.5 * t); },
                  M_PI * r * r * t, Eigen::Vector3d(-r, -r, -0.5 * t), Eigen::Vector3d(r, r, 0.5 * t)};
  for (double x : steps(2.0 * r, spacing)) {
    for (double y : steps(2.0 * r, spacing)) {
      const Eigen::Vector2d q(x - r, y - r);
      if (q.norm() > r) continue;
      s.points.emplace_back(q.x(), q.y(), -0.5 * t);
      s.points.emplace_back(q.x(), q.y(), 0.5 * t);
    }
  }
  for (double z : steps(t, spacing)) {
    for (double a : steps(2.0 * M_PI, spacing / r)) s.points.emplace_back(r * std::cos(a), r * std::sin(a), z - 0.5 * t);
  }
  return s;
}

// A spade paddle: a thin box, centred on the origin.
inline AnalyticShape paddle_shape(const Eigen::Vector3d& size, double spacing) {
  const Eigen::Vector3d half = 0.5 * size;
  AnalyticShape s{"paddle", {}, [half](const Eigen::Vector3d& p) { return box_distance(p, half); },
                  size.prod(), -half, half};
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (double a : steps(size[u], spacing)) {
      for (double b : steps(size[v], spacing)) {
        for (double side : {-1.0, 1.0}) {
          Eigen::Vector3d p;
          p[axis] = side * half[axis];
          p[u] = a - half[u];
          p[v] = b - half[v];
          s.points.push_back(p);
        }
      }
    }
  }
  return s;
}

}  // namespace ttool::test
