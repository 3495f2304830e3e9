// The per-frame refiner and TTool's status machine. docs/tracker.md explains the choices.
#include "ttool/track/tracker.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "color_histograms.hpp"
#include "correspondence_line.hpp"
#include "pose_update.hpp"
#include "ttool/core/error.hpp"

namespace ttool::track {

namespace {

// The model must stay this far in front of the camera for a point to be used.
constexpr double kMinDepthMm = 1.0;

void check_config(const TrackerConfig& c) {
  auto fail = [](const std::string& what) { throw Error("Tracker configuration: " + what + "."); };
  if (!(c.reset_below >= 0.0 && c.reset_below <= c.freeze_below && c.freeze_below <= 1.0))
    fail("reset_below and freeze_below must satisfy 0 <= reset_below <= freeze_below <= 1");
  if (!(c.contour_prior > 0.0 && c.contour_prior < 1.0)) fail("contour_prior must lie in (0, 1)");
  if (c.segment_scales.empty()) fail("segment_scales needs at least one entry, e.g. 6 4 2 1 1");
  for (int s : c.segment_scales)
    if (s < 1 || s > 32) fail("every segment scale must be 1 to 32 pixels");
  if (c.acquisition_rounds < 1 || c.acquisition_rounds > 20) fail("acquisition_rounds must be 1 to 20");
  if (c.newton_steps_per_pass < 1 || c.newton_steps_per_pass > 10) fail("newton_steps_per_pass must be 1 to 10");
  if (c.function_length < 2 || c.function_length % 2 != 0 || c.function_length > 64) fail("function_length must be even, 2 to 64");
  if (c.distribution_length < 2 || c.distribution_length > 64) fail("distribution_length must be 2 to 64");
  if (!(c.function_amplitude > 0.0 && c.function_amplitude < 0.5)) fail("function_amplitude must lie in (0, 0.5)");
  if (!(c.function_slope > 0.0) || !(c.min_variance_segments2 > 0.0)) fail("function_slope and min_variance_segments2 must be positive");
  if (!(c.tikhonov_rotation >= 0.0) || !(c.tikhonov_translation >= 0.0)) fail("the Tikhonov weights must be >= 0");
  if (!(c.line_probability_min >= 0.0 && c.line_probability_min < 1.0)) fail("line_probability_min must lie in [0, 1)");
  if (!(c.tukey_cutoff_sigmas >= 0.0)) fail("tukey_cutoff_sigmas must be >= 0 (0 switches it off)");
  if (!(c.partly_hidden_below >= 0.0 && c.partly_hidden_below <= 1.0)) fail("partly_hidden_below must lie in [0, 1]");
  if (!(c.axial_hold_weight >= 0.0)) fail("axial_hold_weight must be >= 0");
  if (!(c.mount_axial_weight >= 0.0)) fail("mount_axial_weight must be >= 0 (0 switches the mount prior off)");
  if (!(c.mount_learning_rate > 0.0 && c.mount_learning_rate <= 1.0)) fail("mount_learning_rate must lie in (0, 1]");
  if (c.mount_warmup_frames < 0) fail("mount_warmup_frames must be >= 0");
  if (!(c.mount_shake_weight >= 0.0)) fail("mount_shake_weight must be >= 0 (0 switches the shake prior off)");
  if (!(c.mount_shake_deg > 0.0) || !(c.mount_shake_mm > 0.0)) fail("mount_shake_deg and mount_shake_mm must be positive");
  if (!(c.mount_prediction >= 0.0 && c.mount_prediction <= 1.0)) fail("mount_prediction must lie in [0, 1]");
  if (!(c.freeze_shake_bound >= 0.0)) fail("freeze_shake_bound must be >= 0 (0: a FREEZE frame holds the mount pose)");
  if (c.reset_keeps_mount != 0 && c.reset_keeps_mount != 1) fail("reset_keeps_mount must be 0 or 1");
  const int b = c.histogram_bins;
  if (b < 2 || b > 64 || (b & (b - 1)) != 0) fail("histogram_bins must be a power of two from 2 to 64");
  if (!(c.learning_rate_foreground >= 0.0 && c.learning_rate_foreground <= 1.0) ||
      !(c.learning_rate_background >= 0.0 && c.learning_rate_background <= 1.0))
    fail("the learning rates must lie in [0, 1]");
  if (c.acquisition_hypotheses < 1 || c.acquisition_hypotheses > 11) fail("acquisition_hypotheses must be 1 to 11");
  if (!(c.acquisition_margin >= 0.0 && c.acquisition_margin < 1.0)) fail("acquisition_margin must lie in [0, 1)");
  if (c.acquisition_generations < 1 || c.acquisition_generations > 10) fail("acquisition_generations must be 1 to 10");
  if (!(c.acquisition_offset_mm >= 0.0 && c.acquisition_offset_mm <= 100.0)) fail("acquisition_offset_mm must be 0 to 100");
  if (!(c.acquisition_offset_deg >= 0.0 && c.acquisition_offset_deg <= 45.0)) fail("acquisition_offset_deg must be 0 to 45");
  if (!(c.histogram_line_length_px >= 1.0 && c.histogram_line_length_px <= 1000.0)) fail("histogram_line_length_px must be 1 to 1000");
}

bool finite_pose(const Pose& pose) { return pose.matrix().allFinite(); }

// The pose a share `t` of the way from `a` to `b`: rotations slerped, translations mixed.
Pose blend(const Pose& a, const Pose& b, double t) {
  const Eigen::Quaterniond from(a.linear()), to(b.linear());
  Pose out = a;
  out.linear() = from.slerp(t, to).normalized().toRotationMatrix();
  out.translation() = (1.0 - t) * a.translation() + t * b.translation();
  return out;
}

// The outcome of refining one frame from one start.
struct Refinement {
  Pose pose;
  int lines = 0;
  double score = 0.0;
  double visible_share = 0.0;
};

}  // namespace

std::string_view to_string(TrackStatus status) {
  switch (status) {
    case TrackStatus::track: return "TRACK";
    case TrackStatus::freeze: return "FREEZE";
    case TrackStatus::reset: return "RESET";
  }
  return "FREEZE";
}

struct Tracker::State {
  State(ViewpointModel m, Camera c, const Pose& initial, TrackerConfig cfg)
      : model(std::move(m)), camera(std::move(c)), config(std::move(cfg)), pose(initial), initial_pose(initial),
        histograms(config.histogram_bins), lines_model(config) {}

  ViewpointModel model;
  Camera camera;
  TrackerConfig config;
  Pose pose;
  Pose initial_pose;
  ColorHistograms histograms;
  LineModel lines_model;
  bool paused = false;
  bool acquiring = true;  // not locked on since the last pose given from outside
  // True once the colour statistics have learnt from a TRACK frame: they are then never relearnt
  // from scratch at an unconfirmed pose (that would teach them an occluder).
  bool colours_confirmed = false;
  // The mount pose: the mean of the TRACK poses since the last pose given from outside, a running
  // mean once there are many (TrackerConfig::mount_learning_rate).
  std::optional<Pose> mount;
  int tracked_since_outside_pose = 0;

  bool keeps_mount() const {
    return config.mount_axial_weight > 0.0 || config.mount_prediction > 0.0 || config.mount_shake_weight > 0.0;
  }

  void forget_mount() {
    mount.reset();
    tracked_since_outside_pose = 0;
  }

  void update_mount(const Pose& tracked) {
    // The first TRACK frames after a pose from outside are still converging from it (the
    // lines do see the axial position from some views): the mean starts after them.
    if (++tracked_since_outside_pose <= config.mount_warmup_frames) return;
    if (!mount) {
      mount = tracked;
      return;
    }
    const int averaged = tracked_since_outside_pose - config.mount_warmup_frames;
    const double rate = std::max(config.mount_learning_rate, 1.0 / averaged);
    mount = blend(*mount, tracked, rate);
  }

  // True when the camera's motion from `mount` to `T` is within TrackerConfig::freeze_shake_bound
  // shake σ, in both its turn and its shift.
  bool within_shake(const Pose& T, const Pose& mount) const {
    const double bound = config.freeze_shake_bound;
    if (!(bound > 0.0)) return false;
    const Pose motion = T * mount.inverse();
    const double turn_deg = Eigen::AngleAxisd(motion.linear()).angle() * 180.0 / M_PI;
    return turn_deg <= bound * config.mount_shake_deg && motion.translation().norm() <= bound * config.mount_shake_mm;
  }

  const View& view_for(const Pose& T) const {
    const Eigen::Vector3d camera_in_model = -(T.linear().transpose() * T.translation());
    Eigen::Vector3d direction = camera_in_model - model.centre_mm;
    if (direction.norm() < 1e-9) direction = Eigen::Vector3d::UnitZ();
    return model.closest_view(direction.normalized());
  }

  // Projects the nearest view's contour points and samples a line through each usable one.
  std::vector<Line> make_lines(const cv::Mat& bgr, const Pose& T, int scale) const {
    std::vector<Line> lines;
    const View& view = view_for(T);
    lines.reserve(view.points.size());
    const Eigen::Matrix3d R = T.linear();
    for (const ContourPoint& point : view.points) {
      Line line;
      line.position_model = point.position.cast<double>();
      line.normal_model = point.normal.cast<double>();
      const Eigen::Vector3d p_cam = T * line.position_model;
      if (p_cam.z() < kMinDepthMm) continue;
      const auto projection = camera.project_with_jacobian(p_cam);
      if (!projection || !camera.contains(projection->pixel)) continue;
      // The distorted projection's Jacobian maps the model normal to its image direction exactly.
      const Eigen::Vector2d image_normal = projection->jacobian * (R * point.normal.cast<double>());
      const double px_per_mm = image_normal.norm();
      if (!(px_per_mm > 1e-9)) continue;
      line.geometry.centre = projection->pixel;
      line.geometry.normal = image_normal / px_per_mm;
      line.geometry.scale = scale;
      line.geometry.inside_px = point.foreground_distance * px_per_mm;
      line.geometry.outside_px = point.background_distance * px_per_mm;
      if (!lines_model.sample(bgr, histograms, line.geometry, line.log_odds)) continue;
      const LineEvidence evidence = lines_model.evaluate(line.log_odds, scale);
      line.distribution = evidence.distribution;
      line.contour_probability = evidence.contour_probability;
      lines.push_back(std::move(line));
    }
    return lines;
  }

  static double mean_contour_probability(const std::vector<Line>& lines) {
    if (lines.empty()) return 0.0;
    double sum = 0.0;
    for (const Line& line : lines) sum += line.contour_probability;
    const double mean = sum / static_cast<double>(lines.size());
    return std::isfinite(mean) ? mean : 0.0;
  }

  // Share of the lines that see the contour; 0 without lines.
  double visible_share(const std::vector<Line>& lines) const {
    if (lines.empty()) return 0.0;
    int seen = 0;
    for (const Line& line : lines) seen += line.contour_probability >= config.line_probability_min;
    return static_cast<double>(seen) / static_cast<double>(lines.size());
  }

  // Pixels along each line at the final pose: inside the contour for the tool, outside for the background.
  void learn_colours(const cv::Mat& bgr, const Pose& T, bool from_scratch) {
    const std::vector<Line> lines = make_lines(bgr, T, 1);
    std::vector<int> fg, bg;
    for (const Line& line : lines) {
      const double inside = std::min(line.geometry.inside_px, config.histogram_line_length_px);
      const double outside = std::min(line.geometry.outside_px, config.histogram_line_length_px);
      for (double t = 0.5; t <= inside; t += 1.0) {
        const Eigen::Vector2d p = line.geometry.centre - t * line.geometry.normal;
        const int x = static_cast<int>(std::lround(p.x())), y = static_cast<int>(std::lround(p.y()));
        if (x >= 0 && y >= 0 && x < bgr.cols && y < bgr.rows) fg.push_back(histograms.bin(bgr.ptr<cv::Vec3b>(y)[x]));
      }
      for (double t = 0.5; t <= outside; t += 1.0) {
        const Eigen::Vector2d p = line.geometry.centre + t * line.geometry.normal;
        const int x = static_cast<int>(std::lround(p.x())), y = static_cast<int>(std::lround(p.y()));
        if (x >= 0 && y >= 0 && x < bgr.cols && y < bgr.rows) bg.push_back(histograms.bin(bgr.ptr<cv::Vec3b>(y)[x]));
      }
    }
    if (from_scratch) {
      ColorHistograms fresh(config.histogram_bins);
      fresh.learn(fg, bg, 1.0, 1.0);
      if (fresh.initialised()) histograms = fresh;
    } else {
      histograms.learn(fg, bg, config.learning_rate_foreground, config.learning_rate_background);
    }
  }

  // Coarse to fine from `start`, `rounds` times at most: between rounds, while the colour
  // statistics are not confirmed, they are relearnt at the refined pose.
  Refinement refine(const cv::Mat& bgr, const Pose& start, StepPrior prior, int rounds) {
    Refinement out;
    out.pose = start;
    prior.prediction = start;
    for (int round = 0; round < rounds; ++round) {
      for (int scale : config.segment_scales) {
        const std::vector<Line> lines = make_lines(bgr, out.pose, scale);
        prior.partly_hidden = visible_share(lines) < config.partly_hidden_below;
        for (int step = 0; step < config.newton_steps_per_pass; ++step) newton_step(camera, lines, config, prior, out.pose);
      }
      score(bgr, out);
      if (out.lines == 0 || out.score >= config.freeze_below || round + 1 == rounds) break;
      // Statistics learnt at the rough pose mix tool and background; the refined pose is better.
      if (!colours_confirmed) learn_colours(bgr, out.pose, true);
    }
    return out;
  }

  void score(const cv::Mat& bgr, Refinement& r) const {
    const std::vector<Line> lines = make_lines(bgr, r.pose, config.segment_scales.back());
    r.lines = static_cast<int>(lines.size());
    r.score = mean_contour_probability(lines);
    r.visible_share = visible_share(lines);
  }

  // The starts of the lock-on around `start` (TrackerConfig::acquisition_hypotheses): the pose
  // itself, then moved along the tool axis, tilted about the tool's centre and shifted across
  // the axis, the directions in which a camera looking down the bit sees a wrong start least.
  std::vector<Pose> acquisition_starts(const Pose& start) const {
    std::vector<Pose> starts{start};
    const double mm = config.acquisition_offset_mm;
    const double rad = config.acquisition_offset_deg * M_PI / 180.0;
    std::vector<Pose> moves;
    auto shift = [&](const Eigen::Vector3d& t) {
      Pose move = Pose::Identity();
      move.translation() = t;
      moves.push_back(move);
    };
    auto tilt = [&](const Eigen::Vector3d& axis) {
      Pose move = Pose::Identity();
      move.linear() = Eigen::AngleAxisd(rad, axis).toRotationMatrix();
      move.translation() = model.centre_mm - move.linear() * model.centre_mm;
      moves.push_back(move);
    };
    for (double sign : {1.0, -1.0}) shift(sign * mm * Eigen::Vector3d::UnitZ());
    for (double sign : {1.0, -1.0}) tilt(sign * Eigen::Vector3d::UnitX());
    for (double sign : {1.0, -1.0}) tilt(sign * Eigen::Vector3d::UnitY());
    for (double sign : {1.0, -1.0}) shift(sign * mm * Eigen::Vector3d::UnitX());
    for (double sign : {1.0, -1.0}) shift(sign * mm * Eigen::Vector3d::UnitY());
    for (const Pose& move : moves) {
      if (static_cast<int>(starts.size()) >= config.acquisition_hypotheses) break;
      starts.push_back(start * move);  // moves in the model frame
    }
    return starts;
  }

  // Locks on from each start and keeps the one whose contour fits best by acquisition_margin,
  // then searches again around it (TrackerConfig::acquisition_generations). While the colour
  // statistics are not confirmed, each start learns its own, and is scored with statistics
  // learnt at its refined pose: statistics learnt at a wrong pose would flatter it.
  Refinement acquire(const cv::Mat& bgr, const Pose& start, const StepPrior& prior) {
    if (config.acquisition_hypotheses < 2) return refine(bgr, start, prior, config.acquisition_rounds);
    const ColorHistograms before = histograms;
    std::optional<Refinement> best;
    double best_score = 0.0;
    ColorHistograms best_histograms = before;
    Pose centre = start;
    for (int generation = 0; generation < config.acquisition_generations; ++generation) {
      const std::vector<Pose> starts = acquisition_starts(centre);
      for (std::size_t k = generation == 0 ? 0 : 1; k < starts.size(); ++k) {
        histograms = before;
        if (!colours_confirmed && (k > 0 || generation > 0)) learn_colours(bgr, starts[k], true);
        const Refinement as_refined = refine(bgr, starts[k], prior, config.acquisition_rounds);
        const ColorHistograms refined_with = histograms;
        Refinement compared = as_refined;
        if (!colours_confirmed) {
          learn_colours(bgr, compared.pose, true);
          score(bgr, compared);
        }
        if (!best || compared.score > best_score + config.acquisition_margin) {
          best_score = compared.score;
          // The given start keeps what it refined with, statistics and score: unless another
          // start fits clearly better, the lock-on is the single-start one.
          const bool given = k == 0 && generation == 0;
          best = given ? as_refined : compared;
          best_histograms = given ? refined_with : histograms;
        }
      }
      if (best->pose.isApprox(centre, 0.0)) break;
      centre = best->pose;
    }
    histograms = best_histograms;
    return *best;
  }

  void check_frame(const cv::Mat& bgr) const {
    if (bgr.empty() || bgr.type() != CV_8UC3)
      throw Error("Tracker frames must be 8-bit 3-channel BGR images; convert the frame before process().");
    if (bgr.cols != camera.width() || bgr.rows != camera.height())
      throw Error("A tracker frame is " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) + " but the camera is " +
                  std::to_string(camera.width()) + "x" + std::to_string(camera.height()) +
                  "; use the calibration of this video or resize it with Camera::resized().");
  }
};

Tracker::Tracker(ViewpointModel model, Camera camera, const Pose& initial_pose, TrackerConfig config) {
  check_config(config);
  if (model.views.empty()) throw Error("The tracker model has no views; rebuild it with `ttool library prepare-tracker`.");
  if (!finite_pose(initial_pose)) throw Error("The tracker's initial pose has non-finite entries; give a valid T_cm.");
  state_ = std::make_unique<State>(std::move(model), std::move(camera), initial_pose, std::move(config));
}

Tracker::~Tracker() = default;
Tracker::Tracker(Tracker&&) noexcept = default;
Tracker& Tracker::operator=(Tracker&&) noexcept = default;

FrameResult Tracker::process(const cv::Mat& bgr) {
  State& s = *state_;
  s.check_frame(bgr);
  if (!s.histograms.initialised()) s.learn_colours(bgr, s.pose, true);

  FrameResult result;
  result.paused = s.paused;
  if (s.paused) {
    Refinement held;
    held.pose = s.pose;
    s.score(bgr, held);
    result.lines = held.lines;
    result.score = held.score;
    result.visible_share = held.visible_share;
    result.status = TrackStatus::freeze;
    result.pose = s.pose;
    return result;
  }

  // A mount pose while acquiring is one a RESET kept (TrackerConfig::reset_keeps_mount): the lock-on
  // starts from it, under the shake prior, as tracking does.
  Pose start = s.pose;
  if (s.mount && s.config.mount_prediction > 0.0) start = blend(s.pose, *s.mount, s.config.mount_prediction);
  StepPrior prior;
  prior.prediction = start;
  if (s.mount && s.config.mount_axial_weight > 0.0) prior.mount = &*s.mount;
  if (s.mount && s.config.mount_shake_weight > 0.0) prior.shake_centre = &*s.mount;
  const Refinement refinement = s.acquiring ? s.acquire(bgr, start, prior) : s.refine(bgr, start, prior, 1);
  const Pose& refined = refinement.pose;
  result.lines = refinement.lines;
  result.score = refinement.score;
  result.visible_share = refinement.visible_share;

  if (result.lines == 0) {
    result.status = TrackStatus::freeze;
  } else if (result.score < s.config.reset_below) {
    result.status = TrackStatus::reset;
    s.pose = s.initial_pose;
    s.acquiring = true;
    // Without a mount yet, the warm-up starts again from T_i.
    if (s.config.reset_keeps_mount == 0 || !s.mount) s.forget_mount();
  } else if (result.score < s.config.freeze_below) {
    result.status = TrackStatus::freeze;
    // The refined pose is not trusted, but the mount still is: the bit has moved on its mount
    // since the last good frame, and the mount pose is the best guess of where it is now, unless
    // the lines that still see the contour moved it within the vibration.
    if (s.mount && s.config.mount_prediction > 0.0) s.pose = blend(s.pose, *s.mount, s.config.mount_prediction);
    if (prior.shake_centre != nullptr && s.within_shake(refined, *prior.shake_centre)) s.pose = refined;
  } else {
    result.status = TrackStatus::track;
    s.pose = refined;
    s.acquiring = false;
    s.colours_confirmed = true;
    if (s.keeps_mount()) s.update_mount(s.pose);
    s.learn_colours(bgr, s.pose, false);
  }
  result.pose = s.pose;
  return result;
}

const Pose& Tracker::pose() const { return state_->pose; }
const Pose& Tracker::initial_pose() const { return state_->initial_pose; }

void Tracker::set_initial_pose(const Pose& pose) {
  if (!finite_pose(pose)) throw Error("The tracker's initial pose has non-finite entries; give a valid T_cm.");
  state_->initial_pose = pose;
}

void Tracker::set_pose(const Pose& pose) {
  if (!finite_pose(pose)) throw Error("A tracker pose has non-finite entries; give a valid T_cm.");
  state_->pose = pose;
  state_->acquiring = true;
  state_->forget_mount();
}

void Tracker::reset() {
  state_->pose = state_->initial_pose;
  state_->acquiring = true;
  state_->colours_confirmed = false;
  state_->forget_mount();
  state_->histograms.clear();
}

void Tracker::pause() { state_->paused = true; }
void Tracker::resume() { state_->paused = false; }
bool Tracker::paused() const { return state_->paused; }

void Tracker::nudge_translation(Axis camera_axis, double millimetres) {
  PoseInput input(state_->pose, state_->model.centre_mm);
  input.translate(camera_axis, millimetres);
  state_->pose = input.pose();
  state_->forget_mount();  // the user corrects the pose: the old mount would pull it back
}

void Tracker::nudge_rotation(Axis model_axis, double degrees) {
  PoseInput input(state_->pose, state_->model.centre_mm);
  input.rotate(model_axis, degrees);
  state_->pose = input.pose();
  state_->forget_mount();
}

std::vector<Eigen::Vector2d> Tracker::projected_contour() const {
  std::vector<Eigen::Vector2d> pixels;
  const View& view = state_->view_for(state_->pose);
  for (const ContourPoint& point : view.points) {
    const Eigen::Vector3d p_cam = state_->pose * point.position.cast<double>();
    if (p_cam.z() < kMinDepthMm) continue;
    if (auto pixel = state_->camera.project(p_cam)) pixels.push_back(*pixel);
  }
  return pixels;
}

const TrackerConfig& Tracker::config() const { return state_->config; }
const Camera& Tracker::camera() const { return state_->camera; }
const ViewpointModel& Tracker::model() const { return state_->model; }

}  // namespace ttool::track
