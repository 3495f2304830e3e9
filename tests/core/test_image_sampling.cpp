#include <gtest/gtest.h>

#include "ttool/core/image_sampling.hpp"

namespace {

// A linear ramp is reproduced exactly by bilinear interpolation, so any error is the sampler's.
TEST(ImageSampling, BilinearReproducesARampAndClampsAtTheBorder) {
  cv::Mat ramp(4, 5, CV_32FC1);
  for (int y = 0; y < ramp.rows; ++y) {
    for (int x = 0; x < ramp.cols; ++x) ramp.at<float>(y, x) = static_cast<float>(2.0 * x + 10.0 * y);
  }
  EXPECT_NEAR(ttool::sample_bilinear(ramp, 1.25, 2.5), 2.0 * 1.25 + 10.0 * 2.5, 1e-5);
  EXPECT_NEAR(ttool::sample_bilinear(ramp, 4.0, 3.0), 2.0 * 4.0 + 10.0 * 3.0, 1e-5);  // last pixel centre
  EXPECT_NEAR(ttool::sample_bilinear(ramp, -3.0, 1.0), 10.0, 1e-5);                 // clamped to x = 0
  EXPECT_NEAR(ttool::sample_bilinear(ramp, 9.0, 9.0), 38.0, 1e-5);                  // clamped corner
  const cv::Mat column(3, 1, CV_32FC1, cv::Scalar(7.0f));
  EXPECT_NEAR(ttool::sample_bilinear(column, 0.3, 1.5), 7.0, 1e-6);
}

}  // namespace
