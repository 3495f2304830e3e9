#pragma once
// Sampling a single-channel float image between pixel centres.
#include <opencv2/core.hpp>

namespace ttool {

// Bilinear interpolation of a CV_32FC1 image at (x, y), pixel centres at integers (ttool's
// convention). Positions outside are clamped to the border: callers that need another rule
// (e.g. "outside is not paper") test the position first.
double sample_bilinear(const cv::Mat& image, double x, double y);

}  // namespace ttool
