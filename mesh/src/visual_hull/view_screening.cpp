// A wrong mask (a hole or a bite out of the tool) is dropped before it can carve. What such a mask
// misses lies inside its own outline (its convex hull) and is seen as solid by the other views;
// the legitimate disagreements of a view (a thin blade seen edge-on, which alone bounds the
// blade's thickness) lie outside its outline, so they do not count against it.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "carve_steps.hpp"

namespace ttool::mesh::hull_detail {

namespace {

// The entry and exit distances of the ray in the box, or false when it misses.
bool clip_ray(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double& t0,
              double& t1) {
  t0 = 0.0;
  t1 = 1e300;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(direction[a]) < 1e-15) {
      if (origin[a] < box.min()[a] || origin[a] > box.max()[a]) return false;
      continue;
    }
    double near = (box.min()[a] - origin[a]) / direction[a];
    double far = (box.max()[a] - origin[a]) / direction[a];
    if (near > far) std::swap(near, far);
    t0 = std::max(t0, near);
    t1 = std::min(t1, far);
  }
  return t0 <= t1;
}

// Sphere tracing on a field that changes at most `lipschitz` mm per mm.
bool ray_meets_consensus(const HullField& field, int view, const Eigen::AlignedBox3d& bounds, const Eigen::Vector3d& origin,
                         const Eigen::Vector3d& direction, double lipschitz, double min_step) {
  double t = 0.0;
  double t_end = 0.0;
  if (!clip_ray(bounds, origin, direction, t, t_end)) return false;
  while (t <= t_end) {
    const double f = field.evaluate_excluding(origin + t * direction, view);
    if (f <= 0.0) return true;
    t += std::max(f / lipschitz, min_step);
  }
  return false;
}

// Pixels inside the mask's convex hull and more than `band` pixels outside the mask (the hull of
// a digitised outline cuts across its staircase; that is no miss).
cv::Mat notches_and_holes(const cv::Mat& inside, int band) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(inside.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  std::vector<cv::Point> all;
  for (const auto& c : contours) all.insert(all.end(), c.begin(), c.end());
  cv::Mat outline = cv::Mat::zeros(inside.size(), CV_8U);
  if (all.size() >= 3) {
    std::vector<cv::Point> hull;
    cv::convexHull(all, hull);
    cv::fillConvexPoly(outline, hull, cv::Scalar(255));
  }
  cv::Mat near;
  cv::dilate(inside, near, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * band + 1, 2 * band + 1)));
  return outline & ~near;
}

}  // namespace

ViewScreening screen_views(const HullField& field, const Eigen::AlignedBox3d& bounds, double lipschitz, double min_step_mm,
                           double max_share, int max_dropped) {
  ViewScreening screening;
  const std::vector<int>& views = field.active();
  screening.disagreement.assign(static_cast<std::size_t>(field.view_count()), 0.0);
  // About this many rays per view whatever the image size: the share needs ~1 % precision only.
  constexpr double kSamples = 6000.0;
  std::vector<std::size_t> evaluations(views.size(), 0);
  tbb::parallel_for(std::size_t{0}, views.size(), [&](std::size_t v) {
    const int view = views[v];
    const cv::Mat inside = field.inside_mask(view);
    const double mask_area = cv::countNonZero(inside);
    if (mask_area == 0.0) {
      screening.disagreement[static_cast<std::size_t>(view)] = 1.0;
      return;
    }
    const cv::Mat candidates = notches_and_holes(inside, 2);
    const double candidate_area = cv::countNonZero(candidates);
    const int step = std::max(1, static_cast<int>(std::ceil(std::sqrt(candidate_area / kSamples))));
    const Camera& camera = field.camera(view);
    const Eigen::Isometry3d world_from_camera = field.camera_from_world(view).inverse();
    const Eigen::Vector3d origin = world_from_camera.translation();
    std::size_t missed = 0;
    for (int y = step / 2; y < candidates.rows; y += step) {
      const std::uint8_t* row = candidates.ptr<std::uint8_t>(y);
      for (int x = step / 2; x < candidates.cols; x += step) {
        if (!row[x]) continue;
        const auto ray = camera.unproject(Eigen::Vector2d(x, y));
        if (!ray) continue;
        ++evaluations[v];
        if (ray_meets_consensus(field, view, bounds, origin, world_from_camera.linear() * *ray, lipschitz, min_step_mm)) ++missed;
      }
    }
    screening.disagreement[static_cast<std::size_t>(view)] = static_cast<double>(missed) * step * step / mask_area;
  });
  screening.evaluations = std::accumulate(evaluations.begin(), evaluations.end(), std::size_t{0});

  std::vector<int> order(views);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return screening.disagreement[static_cast<std::size_t>(a)] > screening.disagreement[static_cast<std::size_t>(b)];
  });
  for (const int view : order) {
    if (static_cast<int>(screening.dropped.size()) < max_dropped && screening.disagreement[static_cast<std::size_t>(view)] > max_share) {
      screening.dropped.push_back(view);
    }
  }
  std::sort(screening.dropped.begin(), screening.dropped.end());
  for (const int view : views) {
    if (!std::binary_search(screening.dropped.begin(), screening.dropped.end(), view)) screening.kept.push_back(view);
  }
  return screening;
}

}  // namespace ttool::mesh::hull_detail
