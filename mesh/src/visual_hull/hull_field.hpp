#pragma once
// The carving field: per view, the signed distance to the silhouette boundary (positive outside),
// read at the point's projection and scaled from pixels to mm at the point's depth; the hull field
// is the (m+1)-th largest of those over the views that see the point, clipped to the bounds.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>
#include <limits>
#include <vector>

#include "ttool/mesh/visual_hull.hpp"

namespace ttool::mesh::hull_detail {

// Returned where too few views see a point: far outside, so it is carved.
constexpr double kUnseen = 1.0e6;

class HullField {
 public:
  // `with_doubt`: also keep each view's field outside its doubtful pixels (HullView::doubt), an
  // image per view that is only worth its memory when select() is given a larger max_doubtful.
  explicit HullField(const std::vector<HullView>& views, bool with_doubt = false);

  int view_count() const { return static_cast<int>(views_.size()); }
  // The views the field combines, and how many of them may disagree (rank m).
  // `max_doubtful` (>= max_disagreeing, else ignored): how many views may exclude a point in
  // all, counting those that exclude it only through their doubtful pixels.
  void select(std::vector<int> active_views, int max_disagreeing, int min_views_seeing, int max_doubtful = -1);
  void clip_to(const Eigen::AlignedBox3d& bounds) { bounds_ = bounds; }

  double evaluate(const Eigen::Vector3d& x) const { return evaluate_excluding(x, -1); }
  // Only whether f(x) > `above` is needed: may return early with any value > `above` once that is
  // certain (enough views already exclude x by more), which skips most views outside the hull.
  double evaluate_bounded(const Eigen::Vector3d& x, double above) const { return evaluate_excluding(x, -1, above); }
  // The same field without view `excluded` (its opinion is the one being judged).
  double evaluate_excluding(const Eigen::Vector3d& x, int excluded,
                            double above = std::numeric_limits<double>::infinity()) const;
  const std::vector<int>& active() const { return active_; }
  const Camera& camera(int view) const { return views_[static_cast<std::size_t>(view)].camera; }
  Eigen::Isometry3d camera_from_world(int view) const;
  cv::Mat inside_mask(int view) const { return views_[static_cast<std::size_t>(view)].signed_distance_px < 0.0f; }
  int max_disagreeing() const { return max_disagreeing_; }
  // Every view's own value at `x` (mm, positive outside), NaN where the view does not see it.
  void per_view(const Eigen::Vector3d& x, std::vector<double>& values) const;
  // Forward differences of evaluate() from `value` = evaluate(x), normalised; zero where the field
  // is flat.
  Eigen::Vector3d gradient(const Eigen::Vector3d& x, double value, double step) const;

 private:
  struct View {
    Camera camera;
    Eigen::Matrix3d rotation;
    Eigen::Vector3d translation;
    cv::Mat signed_distance_px;  // CV_32F, positive outside, zero on the pixel edge of the mask
    cv::Mat certain_distance_px;  // the same for the mask with its doubtful pixels; empty when it has none
    double mm_per_px_at_unit_depth = 0.0;
  };
  // NaN when the point does not project into the image. With `certain`, also the value outside
  // the view's doubtful pixels there (at most the first; the same when it has none).
  double view_value(const View& view, const Eigen::Vector3d& x, double* certain = nullptr) const;

  std::vector<View> views_;
  std::vector<int> active_;
  int max_disagreeing_ = 0;
  int max_doubtful_ = 0;
  int min_views_seeing_ = 1;
  Eigen::AlignedBox3d bounds_;
};

// Signed distance to an axis-aligned box, positive outside.
double box_signed_distance(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& x);

}  // namespace ttool::mesh::hull_detail
