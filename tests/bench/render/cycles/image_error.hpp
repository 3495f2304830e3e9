#pragma once
// Error measures between rendered images and the equal-error throughput comparison.
#include <string>
#include <vector>

#include "ttool/render/image.hpp"

namespace ttool::bench {

// Root mean square difference over every pixel and channel of two linear RGB images of one size.
double rmse(const std::vector<float>& a, const std::vector<float>& b);
double mean_value(const std::vector<float>& rgb);

struct ErrorPoint {
  double seconds_per_image;
  double rmse;
};

// The time per image at which a renderer measured at `points` (any order) reaches `rmse`:
// linear interpolation of log(time) against log(RMSE) between the two points that bracket it,
// or the nearest segment extended when it lies outside them (`extrapolated` says so).
double seconds_at_rmse(std::vector<ErrorPoint> points, double rmse, bool* extrapolated);

}  // namespace ttool::bench
