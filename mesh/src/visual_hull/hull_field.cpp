#include "hull_field.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "ttool/core/image_sampling.hpp"

namespace ttool::mesh::hull_detail {

namespace {

constexpr double kEdgeBlurPx = 1.0;

// Zero halfway between an inside and an outside pixel centre, so that bilinear reading puts the
// boundary on the pixel edge (masks are sampled at pixel centres).
cv::Mat signed_distance_image(const cv::Mat& mask) {
  cv::Mat inside = mask != 0;
  cv::Mat outside = mask == 0;
  cv::Mat to_outside;
  cv::Mat to_inside;
  cv::distanceTransform(inside, to_outside, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  cv::distanceTransform(outside, to_inside, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  cv::Mat sdf(mask.size(), CV_32F);
  for (int y = 0; y < mask.rows; ++y) {
    const std::uint8_t* in = inside.ptr<std::uint8_t>(y);
    const float* d_out = to_outside.ptr<float>(y);
    const float* d_in = to_inside.ptr<float>(y);
    float* s = sdf.ptr<float>(y);
    for (int x = 0; x < mask.cols; ++x) s[x] = in[x] ? -(d_out[x] - 0.5f) : (d_in[x] - 0.5f);
  }
  // The zero level of a binary mask is a staircase; a pixel-wide blur puts it on the edge's mean
  // line (a quarter of the error on straight edges, measured) at the price of rounding corners.
  cv::GaussianBlur(sdf, sdf, cv::Size(5, 5), kEdgeBlurPx, kEdgeBlurPx, cv::BORDER_REPLICATE);
  return sdf;
}

}  // namespace

double box_signed_distance(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& x) {
  const Eigen::Vector3d below = box.min() - x;
  const Eigen::Vector3d above = x - box.max();
  const Eigen::Vector3d outside = below.cwiseMax(above);
  const double inside_depth = outside.maxCoeff();
  if (inside_depth <= 0.0) return inside_depth;
  return outside.cwiseMax(0.0).norm();
}

HullField::HullField(const std::vector<HullView>& views, bool with_doubt) {
  views_.reserve(views.size());
  for (const HullView& v : views) {
    View view{v.camera, v.camera_from_world.linear(), v.camera_from_world.translation(), signed_distance_image(v.mask),
              cv::Mat(), 2.0 / (v.camera.fx() + v.camera.fy())};
    if (with_doubt && !v.doubt.empty() && cv::countNonZero(v.doubt) > 0) {
      view.certain_distance_px = signed_distance_image((v.mask != 0) | (v.doubt != 0));
    }
    views_.push_back(std::move(view));
  }
  for (int i = 0; i < view_count(); ++i) active_.push_back(i);
}

void HullField::select(std::vector<int> active_views, int max_disagreeing, int min_views_seeing, int max_doubtful) {
  active_ = std::move(active_views);
  max_disagreeing_ = std::max(0, max_disagreeing);
  max_doubtful_ = std::max(max_disagreeing_, max_doubtful);
  min_views_seeing_ = std::max({1, min_views_seeing, max_disagreeing_ + 1});
}

double HullField::view_value(const View& view, const Eigen::Vector3d& x, double* certain) const {
  const Eigen::Vector3d p = view.rotation * x + view.translation;
  const auto pixel = view.camera.project(p);
  if (!pixel || !view.camera.contains(*pixel)) {
    if (certain) *certain = std::numeric_limits<double>::quiet_NaN();
    return std::numeric_limits<double>::quiet_NaN();
  }
  const double scale = p.z() * view.mm_per_px_at_unit_depth;
  const double value = sample_bilinear(view.signed_distance_px, pixel->x(), pixel->y()) * scale;
  if (certain) {
    *certain = view.certain_distance_px.empty()
                   ? value
                   : sample_bilinear(view.certain_distance_px, pixel->x(), pixel->y()) * scale;
  }
  return value;
}

void HullField::per_view(const Eigen::Vector3d& x, std::vector<double>& values) const {
  values.resize(views_.size());
  for (std::size_t i = 0; i < views_.size(); ++i) values[i] = view_value(views_[i], x);
}

Eigen::Isometry3d HullField::camera_from_world(int view) const {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = views_[static_cast<std::size_t>(view)].rotation;
  pose.translation() = views_[static_cast<std::size_t>(view)].translation;
  return pose;
}

double HullField::evaluate_excluding(const Eigen::Vector3d& x, int excluded, double above) const {
  const double clip = bounds_.isEmpty() ? -kUnseen : box_signed_distance(bounds_, x);
  // Far outside the bounds nothing else matters (and the box is exact).
  if (clip > 0.0) return clip;
  // seen: every view's value; certain: the same outside the doubtful pixels (equal without doubt).
  thread_local std::vector<double> seen, certain;
  seen.clear();
  certain.clear();
  const bool doubtful = max_doubtful_ > max_disagreeing_;
  int excluding = 0, excluding_at_all = 0;
  for (const int index : active_) {
    if (index == excluded) continue;
    double sure = 0.0;
    const double value = view_value(views_[static_cast<std::size_t>(index)], x, doubtful ? &sure : nullptr);
    if (std::isnan(value)) continue;
    if (!doubtful) sure = value;
    seen.push_back(value);
    certain.push_back(sure);
    // The (m+1)-th largest is at least the smallest of m+1 values above the bound.
    if (sure > above && ++excluding > max_disagreeing_) return std::max(sure, above + 1e-9);
    if (doubtful && value > above && ++excluding_at_all > max_doubtful_) return std::max(value, above + 1e-9);
  }
  const int needed = excluded >= 0 ? std::max(max_disagreeing_ + 1, min_views_seeing_ - 1) : min_views_seeing_;
  if (static_cast<int>(seen.size()) < needed) return kUnseen;
  const auto rank = certain.begin() + max_disagreeing_;
  std::nth_element(certain.begin(), rank, certain.end(), std::greater<double>());
  double f = *rank;
  if (doubtful && static_cast<int>(seen.size()) > max_doubtful_) {
    const auto rank_all = seen.begin() + max_doubtful_;
    std::nth_element(seen.begin(), rank_all, seen.end(), std::greater<double>());
    f = std::max(f, *rank_all);
  }
  return std::max(f, clip);
}

Eigen::Vector3d HullField::gradient(const Eigen::Vector3d& x, double value, double step) const {
  Eigen::Vector3d g;
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d[a] = step;
    g[a] = evaluate(x + d) - value;
  }
  const double n = g.norm();
  return n > 0.0 ? Eigen::Vector3d(g / n) : Eigen::Vector3d::Zero();
}

}  // namespace ttool::mesh::hull_detail
