#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <opencv2/imgproc.hpp>

#include "aruco_dictionary.hpp"
#include "detect_grey.hpp"
#include "ttool/core/error.hpp"
#include "ttool/scale/detect.hpp"
#include "ttool/scale/marker_codes.hpp"

namespace ttool::scale {

namespace detail {

cv::Mat grey_u8(const cv::Mat& image) {
  if (image.empty() || image.depth() != CV_8U) {
    throw Error("the image to detect markers in is empty or not 8-bit; read photos as 8-bit grey or colour.");
  }
  if (image.channels() == 1) return image;
  cv::Mat grey;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4) cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  else throw Error("the image to detect markers in has neither 1, 3 nor 4 channels; read photos as grey or colour.");
  return grey;
}

}  // namespace detail

std::vector<MarkerDetection> detect_aruco_markers(const cv::Mat& image, const std::string& dictionary_name) {
  const auto dictionary = detail::aruco_dictionary(dictionary_name);
  if (!dictionary) {
    throw Error(fmt::format("`{}` is not an ArUco dictionary; use one of {}.", dictionary_name, known_dictionaries()));
  }
  const cv::Mat grey = detail::grey_u8(image);
  auto parameters = cv::aruco::DetectorParameters::create();
  parameters->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  // OpenCV stops refining at 0.1 px steps by default; the scale needs a hundredth of that.
  parameters->cornerRefinementMinAccuracy = 1e-3;
  parameters->cornerRefinementMaxIterations = 100;
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(grey, dictionary, corners, ids, parameters);
  std::vector<MarkerDetection> markers;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    MarkerDetection m;
    m.id = ids[i];
    for (int k = 0; k < 4; ++k) m.corners[k] = {corners[i][k].x, corners[i][k].y};
    markers.push_back(m);
  }
  std::sort(markers.begin(), markers.end(), [](const MarkerDetection& a, const MarkerDetection& b) {
    return a.id != b.id ? a.id < b.id : a.corners[0].x() < b.corners[0].x();
  });
  return markers;
}

std::vector<CornerObservation> marker_corner_observations(const std::vector<MarkerDetection>& markers) {
  std::vector<CornerObservation> out;
  for (const MarkerDetection& m : markers) {
    for (int k = 0; k < 4; ++k) out.push_back({marker_corner_id(m.id, k), m.corners[k]});
  }
  return out;
}

}  // namespace ttool::scale
