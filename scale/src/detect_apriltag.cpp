#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <algorithm>
#include <memory>

#include "detect_grey.hpp"
#include "ttool/core/error.hpp"
#include "ttool/scale/detect.hpp"

namespace ttool::scale {

namespace {

struct DetectorDeleter {
  void operator()(apriltag_detector_t* d) const { apriltag_detector_destroy(d); }
};
struct FamilyDeleter {
  void operator()(apriltag_family_t* f) const { tag36h11_destroy(f); }
};
struct DetectionsDeleter {
  void operator()(zarray_t* z) const { apriltag_detections_destroy(z); }
};

}  // namespace

std::vector<MarkerDetection> detect_apriltags(const cv::Mat& image, const AprilTagOptions& options) {
  const cv::Mat grey = detail::grey_u8(image);
  // The detector writes its decoding tables into the family, so each call owns one. The
  // detector goes first: it frees those tables.
  std::unique_ptr<apriltag_family_t, FamilyDeleter> family{tag36h11_create()};
  std::unique_ptr<apriltag_detector_t, DetectorDeleter> detector{apriltag_detector_create()};
  if (!family || !detector) throw Error("the AprilTag library could not create its detector; check libapriltag3.");
  apriltag_detector_add_family_bits(detector.get(), family.get(), std::clamp(options.max_hamming, 0, 2));
  detector->quad_decimate = std::max(1.0f, options.quad_decimate);
  detector->quad_sigma = options.quad_sigma;
  detector->nthreads = std::max(1, options.threads);
  detector->refine_edges = options.refine_edges;
  image_u8_t view{grey.cols, grey.rows, static_cast<int32_t>(grey.step[0]), const_cast<uint8_t*>(grey.ptr<uint8_t>())};
  std::unique_ptr<zarray_t, DetectionsDeleter> detections{apriltag_detector_detect(detector.get(), &view)};
  std::vector<MarkerDetection> markers;
  for (int i = 0; i < zarray_size(detections.get()); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(detections.get(), i, &det);
    if (det->hamming > options.max_hamming) continue;
    MarkerDetection m;
    m.id = det->id;
    // AprilTag lists the corners counter-clockwise from the tag's bottom-left: BL, BR, TR, TL.
    constexpr int kFromAprilTag[4] = {3, 2, 1, 0};
    for (int k = 0; k < 4; ++k) {
      const double* p = det->p[kFromAprilTag[k]];
      m.corners[k] = {p[0] - 0.5, p[1] - 0.5};
    }
    markers.push_back(m);
  }
  std::sort(markers.begin(), markers.end(), [](const MarkerDetection& a, const MarkerDetection& b) {
    if (a.id != b.id) return a.id < b.id;
    if (a.corners[0].x() != b.corners[0].x()) return a.corners[0].x() < b.corners[0].x();
    return a.corners[0].y() < b.corners[0].y();
  });
  return markers;
}

}  // namespace ttool::scale
