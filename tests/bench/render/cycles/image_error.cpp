#include "image_error.hpp"

#include <algorithm>
#include <cmath>

#include "ttool/core/error.hpp"

namespace ttool::bench {

double rmse(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size() || a.empty()) throw Error("the images compared by RMSE differ in size; render both at one size.");
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = static_cast<double>(a[i]) - b[i];
    sum += d * d;
  }
  return std::sqrt(sum / a.size());
}

double mean_value(const std::vector<float>& rgb) {
  double sum = 0.0;
  for (float v : rgb) sum += v;
  return rgb.empty() ? 0.0 : sum / rgb.size();
}

double seconds_at_rmse(std::vector<ErrorPoint> points, double target, bool* extrapolated) {
  if (points.size() < 2) throw Error("the equal-RMSE comparison needs at least two sample counts per renderer.");
  std::sort(points.begin(), points.end(), [](const ErrorPoint& p, const ErrorPoint& q) { return p.rmse < q.rmse; });
  std::size_t i = 0;  // segment [i, i + 1]
  while (i + 2 < points.size() && points[i + 1].rmse < target) ++i;
  *extrapolated = target < points.front().rmse || target > points.back().rmse;
  const double x0 = std::log(points[i].rmse), x1 = std::log(points[i + 1].rmse);
  const double y0 = std::log(points[i].seconds_per_image), y1 = std::log(points[i + 1].seconds_per_image);
  const double t = x1 != x0 ? (std::log(target) - x0) / (x1 - x0) : 0.0;
  return std::exp(y0 + t * (y1 - y0));
}

}  // namespace ttool::bench
