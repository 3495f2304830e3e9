#include "pose_update.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>

namespace ttool::track {

namespace {

// The model must stay this far in front of the camera for a point to be used.
constexpr double kMinDepthMm = 1.0;
// A single step never turns or moves the model more than this: the quadratic model of the line
// distributions holds only near the current pose.
constexpr double kMaxStepRadians = 0.2;
constexpr double kMaxStepMm = 20.0;
// cos 45°: a contour normal closer than this to the tool axis belongs to the tip end.
constexpr double kTipEndCosine = 0.7071;

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// Tukey's biweight IRLS weight of a residual of `r` standard deviations; 1 without a cut-off.
double tukey_weight(double r, double c) {
  if (!(c > 0.0)) return 1.0;
  const double u = r / c;
  if (std::abs(u) >= 1.0) return 0.0;
  const double s = 1.0 - u * u;
  return s * s;
}

// Holds the translation along the tool axis to `reference`: + weight (o + v_z)², o the axial
// offset of T from it in the current model frame (the step's frame).
void add_axial_hold(const Pose& reference, double weight, const Pose& T, Matrix6d& H, Vector6d& g) {
  const Eigen::Vector3d offset = T.linear().transpose() * (T.translation() - reference.translation());
  H(5, 5) += weight;
  g(5) += weight * offset.z();
}

// The shake prior: S = T · T_mount⁻¹ is the camera's motion from the mount. A model-frame step θ
// = (ω, v) moves it by the adjoint ξ = Ad_T θ = (R ω, t × R ω + R v), so to first order the cost
// (s + Aθ)ᵀ Λ (s + Aθ), s = (log R_s, t_s), adds AᵀΛA to H and AᵀΛs to g.
void add_shake_prior(const Pose& mount, const TrackerConfig& config, const Pose& T, Matrix6d& H, Vector6d& g) {
  const Pose S = T * mount.inverse();
  const Eigen::AngleAxisd turn(S.linear());
  Vector6d s;
  s << turn.angle() * turn.axis(), S.translation();
  const Eigen::Matrix3d R = T.linear();
  Eigen::Matrix3d t_hat;
  t_hat << 0.0, -T.translation().z(), T.translation().y(), T.translation().z(), 0.0, -T.translation().x(),
      -T.translation().y(), T.translation().x(), 0.0;
  Matrix6d A = Matrix6d::Zero();
  A.topLeftCorner<3, 3>() = R;
  A.bottomLeftCorner<3, 3>() = t_hat * R;
  A.bottomRightCorner<3, 3>() = R;
  const double sigma_rad = config.mount_shake_deg * M_PI / 180.0;
  Vector6d lambda;
  lambda << Eigen::Vector3d::Constant(1.0 / (sigma_rad * sigma_rad)),
      Eigen::Vector3d::Constant(1.0 / (config.mount_shake_mm * config.mount_shake_mm));
  lambda *= config.mount_shake_weight;
  H.noalias() += A.transpose() * lambda.asDiagonal() * A;
  g.noalias() += A.transpose() * lambda.asDiagonal() * s;
}

}  // namespace

bool is_tip_end_line(const Line& line) { return line.normal_model.z() > kTipEndCosine; }

double line_weight(const Line& line, const TrackerConfig& config, const StepPrior& prior) {
  if (prior.partly_hidden && is_tip_end_line(line)) return 0.0;
  if (line.contour_probability < config.line_probability_min) return 0.0;
  return 1.0;
}

int newton_step(const Camera& camera, const std::vector<Line>& lines, const TrackerConfig& config, const StepPrior& prior,
                Pose& T) {
  Matrix6d H = Matrix6d::Zero();
  Vector6d g = Vector6d::Zero();
  const Eigen::Matrix3d R = T.linear();
  int used = 0;
  for (const Line& line : lines) {
    const double validity = line_weight(line, config, prior);
    if (validity <= 0.0) continue;
    const Eigen::Vector3d p_cam = T * line.position_model;
    if (p_cam.z() < kMinDepthMm) continue;
    const auto projection = camera.project_with_jacobian(p_cam);
    if (!projection) continue;
    const double along = line.geometry.normal.dot(projection->pixel - line.geometry.centre);
    const double residual = along - line.distribution.mean_px;
    const double sigma = std::sqrt(line.distribution.variance_px2);
    const double weight = validity * tukey_weight(residual / sigma, config.tukey_cutoff_sigmas) / line.distribution.variance_px2;
    if (!(weight > 0.0)) continue;
    const Eigen::Vector3d b = R.transpose() * (projection->jacobian.transpose() * line.geometry.normal);
    Vector6d j;
    j << line.position_model.cross(b), b;
    H.noalias() += weight * j * j.transpose();
    g.noalias() += weight * residual * j;
    ++used;
  }
  if (used == 0) return 0;
  H.diagonal().head<3>().array() += config.tikhonov_rotation;
  H.diagonal().tail<3>().array() += config.tikhonov_translation;
  if (prior.partly_hidden && config.axial_hold_weight > 0.0)
    add_axial_hold(prior.prediction, config.axial_hold_weight, T, H, g);
  if (prior.mount != nullptr) add_axial_hold(*prior.mount, config.mount_axial_weight, T, H, g);
  if (prior.shake_centre != nullptr) add_shake_prior(*prior.shake_centre, config, T, H, g);
  const Vector6d theta = -H.ldlt().solve(g);
  if (!theta.allFinite()) return 0;
  Eigen::Vector3d omega = theta.head<3>(), v = theta.tail<3>();
  if (omega.norm() > kMaxStepRadians) omega *= kMaxStepRadians / omega.norm();
  if (v.norm() > kMaxStepMm) v *= kMaxStepMm / v.norm();
  Pose next = T;
  next.translation() += R * v;
  if (omega.norm() > 0.0) next.linear() = R * Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix();
  if (next.matrix().allFinite()) T = next;
  return used;
}

}  // namespace ttool::track
