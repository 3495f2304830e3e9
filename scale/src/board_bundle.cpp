#include "ttool/scale/board_bundle.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <optional>

#include "ttool/core/error.hpp"

namespace ttool::scale {

namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix63d = Eigen::Matrix<double, 6, 3>;

struct Pose {
  const Camera* camera = nullptr;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // world → camera
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
};

struct Observation {
  int pose = 0;
  int point = -1;                                    // -1: a board corner at `fixed`
  Eigen::Vector3d fixed = Eigen::Vector3d::Zero();
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double weight = 1.0;
  bool active = true;
};

struct Problem {
  std::vector<Pose> poses;
  std::vector<Eigen::Vector3d> points;
  std::vector<Observation> observations;
  std::vector<std::vector<int>> observations_of_point;
};

Eigen::Vector3d world_point(const Problem& p, const Observation& o) {
  return o.point < 0 ? o.fixed : p.points[static_cast<std::size_t>(o.point)];
}

std::optional<Eigen::Vector2d> residual(const Problem& p, const Observation& o) {
  const Pose& pose = p.poses[static_cast<std::size_t>(o.pose)];
  const auto pixel = pose.camera->project(pose.R * world_point(p, o) + pose.t);
  if (!pixel) return std::nullopt;
  return Eigen::Vector2d(*pixel - o.pixel);
}

// Huber: quadratic within k, linear beyond; the IRLS weight of a residual of norm e.
double huber_cost(double e, double k) { return e <= k ? e * e : 2.0 * k * e - k * k; }
double huber_weight(double e, double k) { return e <= k ? 1.0 : k / e; }

// nullopt when a point leaves a camera's valid field: the step that did it is rejected.
std::optional<double> total_cost(const Problem& p, double k) {
  double cost = 0.0;
  for (const Observation& o : p.observations) {
    if (!o.active) continue;
    const auto r = residual(p, o);
    if (!r) return std::nullopt;
    cost += o.weight * huber_cost(r->norm(), k);
  }
  return cost;
}

struct Step {
  std::vector<Vector6d> pose;
  std::vector<Eigen::Vector3d> point;
};

// One damped Gauss–Newton step with the points eliminated (Schur complement on the poses).
std::optional<Step> solve_step(const Problem& p, double k, double lambda) {
  const std::size_t n_pose = p.poses.size(), n_point = p.points.size();
  std::vector<Matrix6d> Hcc(n_pose, Matrix6d::Zero());
  std::vector<Vector6d> gc(n_pose, Vector6d::Zero());
  std::vector<Eigen::Matrix3d> Hpp(n_point, Eigen::Matrix3d::Zero());
  std::vector<Eigen::Vector3d> gp(n_point, Eigen::Vector3d::Zero());
  std::vector<Matrix63d> Hcp(p.observations.size(), Matrix63d::Zero());
  for (std::size_t i = 0; i < p.observations.size(); ++i) {
    const Observation& o = p.observations[i];
    if (!o.active) continue;
    const Pose& pose = p.poses[static_cast<std::size_t>(o.pose)];
    const Eigen::Vector3d pc = pose.R * world_point(p, o) + pose.t;
    const auto proj = pose.camera->project_with_jacobian(pc);
    if (!proj) return std::nullopt;
    const Eigen::Vector2d r = proj->pixel - o.pixel;
    const double w = o.weight * huber_weight(r.norm(), k);
    // p_cam' = exp(w) p_cam + dt: d/dw = -[p_cam]x, d/dt = I.
    Eigen::Matrix<double, 3, 6> dpc;
    dpc << 0, pc.z(), -pc.y(), 1, 0, 0, -pc.z(), 0, pc.x(), 0, 1, 0, pc.y(), -pc.x(), 0, 0, 0, 1;
    const Eigen::Matrix<double, 2, 6> Jc = proj->jacobian * dpc;
    const auto c = static_cast<std::size_t>(o.pose);
    Hcc[c] += w * Jc.transpose() * Jc;
    gc[c] += w * Jc.transpose() * r;
    if (o.point >= 0) {
      const Eigen::Matrix<double, 2, 3> Jp = proj->jacobian * pose.R;
      const auto q = static_cast<std::size_t>(o.point);
      Hpp[q] += w * Jp.transpose() * Jp;
      gp[q] += w * Jp.transpose() * r;
      Hcp[i] = w * Jc.transpose() * Jp;
    }
  }
  const auto N = static_cast<Eigen::Index>(6 * n_pose);
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(N, N);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(N);
  for (std::size_t c = 0; c < n_pose; ++c) {
    Matrix6d H = Hcc[c];
    H.diagonal() *= 1.0 + lambda;
    H.diagonal().array() += 1e-9;
    S.block<6, 6>(static_cast<Eigen::Index>(6 * c), static_cast<Eigen::Index>(6 * c)) += H;
    b.segment<6>(static_cast<Eigen::Index>(6 * c)) += gc[c];
  }
  std::vector<Eigen::Matrix3d> Hpp_inv(n_point);
  for (std::size_t q = 0; q < n_point; ++q) {
    Eigen::Matrix3d H = Hpp[q];
    H.diagonal() *= 1.0 + lambda;
    H.diagonal().array() += 1e-9;
    Hpp_inv[q] = H.inverse();
    const auto& obs = p.observations_of_point[q];
    for (int i : obs) {
      const Observation& oi = p.observations[static_cast<std::size_t>(i)];
      if (!oi.active) continue;
      const Matrix63d A = Hcp[static_cast<std::size_t>(i)] * Hpp_inv[q];
      const auto ci = static_cast<Eigen::Index>(6 * oi.pose);
      b.segment<6>(ci) -= A * gp[q];
      for (int j : obs) {
        const Observation& oj = p.observations[static_cast<std::size_t>(j)];
        if (!oj.active) continue;
        S.block<6, 6>(ci, static_cast<Eigen::Index>(6 * oj.pose)) -= A * Hcp[static_cast<std::size_t>(j)].transpose();
      }
    }
  }
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(S);
  if (ldlt.info() != Eigen::Success) return std::nullopt;
  const Eigen::VectorXd dc = ldlt.solve(-b);
  if (!dc.allFinite()) return std::nullopt;
  Step step;
  step.pose.resize(n_pose);
  for (std::size_t c = 0; c < n_pose; ++c) step.pose[c] = dc.segment<6>(static_cast<Eigen::Index>(6 * c));
  step.point.resize(n_point);
  for (std::size_t q = 0; q < n_point; ++q) {
    Eigen::Vector3d rhs = gp[q];
    for (int i : p.observations_of_point[q]) {
      const Observation& oi = p.observations[static_cast<std::size_t>(i)];
      if (oi.active) rhs += Hcp[static_cast<std::size_t>(i)].transpose() * step.pose[static_cast<std::size_t>(oi.pose)];
    }
    step.point[q] = -Hpp_inv[q] * rhs;
  }
  return step;
}

Problem applied(const Problem& p, const Step& s) {
  Problem out = p;
  for (std::size_t c = 0; c < p.poses.size(); ++c) {
    const Eigen::Vector3d w = s.pose[c].head<3>();
    const double angle = w.norm();
    const Eigen::Matrix3d dR =
        angle > 0.0 ? Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
    out.poses[c].R = dR * p.poses[c].R;
    out.poses[c].t = dR * p.poses[c].t + s.pose[c].tail<3>();
  }
  for (std::size_t q = 0; q < p.points.size(); ++q) out.points[q] += s.point[q];
  return out;
}

// Levenberg–Marquardt; returns the iterations taken.
int minimise(Problem& p, const BoardBundleOptions& options, int max_iterations) {
  double lambda = 1e-4;
  auto cost = total_cost(p, options.huber_px);
  if (!cost) return 0;
  int it = 0;
  for (; it < max_iterations; ++it) {
    bool accepted = false;
    for (int attempt = 0; attempt < 10 && !accepted; ++attempt) {
      const auto step = solve_step(p, options.huber_px, lambda);
      if (step) {
        Problem trial = applied(p, *step);
        const auto trial_cost = total_cost(trial, options.huber_px);
        if (trial_cost && *trial_cost <= *cost) {
          const double drop = (*cost - *trial_cost) / std::max(*cost, 1e-300);
          p = std::move(trial);
          cost = trial_cost;
          lambda = std::max(lambda / 3.0, 1e-9);
          accepted = true;
          if (drop < options.tolerance) return it + 1;
          continue;
        }
      }
      lambda *= 8.0;
    }
    if (!accepted) break;
  }
  return it;
}

struct Rms {
  double points = 0.0, board = 0.0;
};

Rms rms(const Problem& p) {
  double sp = 0.0, sb = 0.0;
  int np = 0, nb = 0;
  for (const Observation& o : p.observations) {
    if (!o.active) continue;
    const auto r = residual(p, o);
    if (!r) continue;
    (o.point < 0 ? sb : sp) += r->squaredNorm();
    ++(o.point < 0 ? nb : np);
  }
  return {np ? std::sqrt(sp / np) : 0.0, nb ? std::sqrt(sb / nb) : 0.0};
}

}  // namespace

BoardBundleReport refine_with_board(SparseModel& model, const std::map<int, std::vector<CornerObservation>>& corners,
                                    const std::map<int, Eigen::Vector3d>& board_points_mm,
                                    const BoardBundleOptions& options) {
  Problem problem;
  std::map<int, int> pose_of_image;
  for (const auto& [id, image] : model.images) {
    pose_of_image[id] = static_cast<int>(problem.poses.size());
    problem.poses.push_back({&model.cameras.at(image.camera_id), image.camera_from_world.linear(),
                             image.camera_from_world.translation()});
  }
  BoardBundleReport report;
  report.images = static_cast<int>(problem.poses.size());
  int images_on_board = 0;
  for (const auto& [image_id, observed] : corners) {
    const auto pose = pose_of_image.find(image_id);
    if (pose == pose_of_image.end()) continue;
    int here = 0;
    for (const CornerObservation& c : observed) {
      const auto at = board_points_mm.find(c.corner_id);
      if (at == board_points_mm.end()) continue;
      problem.observations.push_back({pose->second, -1, at->second, c.pixel, options.board_weight, true});
      ++here;
    }
    report.board_observations += here;
    if (here >= 3) ++images_on_board;
  }
  if (images_on_board == 0) {
    throw Error("no registered photo shows 3 board corners, so the board cannot hold the cameras; take photos that "
                "show the whole board.");
  }
  std::vector<std::int64_t> point_ids;
  for (const auto& [id, point] : model.points) {
    if (point.track.size() < 2) continue;
    const int q = static_cast<int>(problem.points.size());
    problem.points.push_back(point.position);
    point_ids.push_back(id);
    problem.observations_of_point.emplace_back();
    for (const ColmapTrackElement& e : point.track) {
      const ColmapImage& image = model.images.at(e.image_id);
      problem.observations_of_point.back().push_back(static_cast<int>(problem.observations.size()));
      problem.observations.push_back({pose_of_image.at(e.image_id), q, Eigen::Vector3d::Zero(),
                                      image.keypoints.at(static_cast<std::size_t>(e.keypoint_index)), 1.0, true});
      ++report.point_observations;
    }
  }
  report.points = static_cast<int>(problem.points.size());
  const Rms before = rms(problem);
  report.point_rms_px_before = before.points;
  report.board_rms_px_before = before.board;

  report.iterations = minimise(problem, options, options.max_iterations);
  // Stray matches (and corners the tool half hides) pull even a robust fit a little: drop what is
  // still far off and solve once more.
  for (Observation& o : problem.observations) {
    const auto r = residual(problem, o);
    if (!r || r->norm() > options.max_error_px) {
      o.active = false;
      ++report.observations_dropped;
    }
  }
  if (report.observations_dropped > 0) report.iterations += minimise(problem, options, options.max_iterations);
  const Rms after = rms(problem);
  report.point_rms_px_after = after.points;
  report.board_rms_px_after = after.board;

  for (const auto& [id, index] : pose_of_image) {
    const Pose& pose = problem.poses[static_cast<std::size_t>(index)];
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = pose.R;
    T.translation() = pose.t;
    model.images.at(id).camera_from_world = T;
  }
  for (std::size_t q = 0; q < point_ids.size(); ++q) {
    ColmapPoint& point = model.points.at(point_ids[q]);
    point.position = problem.points[q];
    double sum = 0.0;
    int n = 0;
    for (int i : problem.observations_of_point[q]) {
      const auto r = residual(problem, problem.observations[static_cast<std::size_t>(i)]);
      if (!r) continue;
      sum += r->norm();
      ++n;
    }
    point.error = n ? sum / n : point.error;
  }
  return report;
}

}  // namespace ttool::scale
