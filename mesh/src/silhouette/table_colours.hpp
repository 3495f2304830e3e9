#pragma once
// The colours a photo shows of the table where nothing can stand, so that the table test can
// refuse a match between views that look at the same table point through the same tool.
#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

#include "ttool/mesh/silhouette.hpp"

namespace ttool::mesh {

// A disc on the board plane round the page: the table near enough to be lit and seen as beside
// the tool is, not the far room.
struct PlaneDisc {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius_mm = 0.0;
};
// Centred on the page as the views see it, with the page's diagonal as radius.
PlaneDisc table_near_the_page(const std::vector<cv::Mat>& verdicts, const std::vector<PixelRays>& rays);

class TableColours {
 public:
  // From the off-page pixels of one view whose rays miss the capture volume and meet the plane
  // inside `near` (`blurred` is the view's CV_32FC3 image, blurred as the table test compares it).
  TableColours(const cv::Mat& blurred, const cv::Mat& verdicts, const PixelRays& rays, const PlaneDisc& near);
  // Within about one bin (16 levels a channel) of a colour the table shows; true when the view
  // shows too little of the table to tell.
  bool table_like(const cv::Vec3f& bgr) const;

 private:
  std::vector<std::uint8_t> seen_;
  bool known_ = false;
};

}  // namespace ttool::mesh
