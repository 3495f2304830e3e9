#pragma once
#include <opencv2/core/mat.hpp>

namespace ttool::scale::detail {

// The 8-bit grey image the detectors need, from 8-bit grey, BGR or BGRA; throws ttool::Error for
// an empty image or another pixel type.
cv::Mat grey_u8(const cv::Mat& image);

}  // namespace ttool::scale::detail
