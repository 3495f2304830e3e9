// Photos → silhouettes: board cues (and, for a set of views, the multi-view bound) seed GrabCut
// inside the projected capture volume; the result is cleaned of specks and given a confidence.
#include <fmt/format.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "silhouette_confidence.hpp"
#include "ttool/core/error.hpp"
#include "ttool/mesh/silhouette.hpp"

namespace ttool::mesh {

namespace {

// Keeps the connected parts of at least `fraction` of the largest one.
cv::Mat without_specks(const cv::Mat& mask, double fraction) {
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  int largest = 0;
  for (int i = 1; i < count; ++i) largest = std::max(largest, stats.at<int>(i, cv::CC_STAT_AREA));
  cv::Mat out = cv::Mat::zeros(mask.size(), CV_8UC1);
  for (int i = 1; i < count; ++i) {
    if (stats.at<int>(i, cv::CC_STAT_AREA) >= fraction * largest) out.setTo(255, labels == i);
  }
  return out;
}

cv::Mat grabcut_mask(const cv::Mat& bgr, const cv::Mat& seeds, const cv::Rect& roi, int iterations) {
  cv::Mat labels = seeds(roi).clone();
  // GrabCut weighs its smoothness by the image's mean neighbour difference, which pixel noise
  // inflates: the boundary then follows the image's edges less and cuts the tool's tips and
  // corners. A 3 x 3 median takes the noise and keeps the edges (on the bench's 4-spp renders it
  // halved the masks' inward bias; a Gaussian of 1 px blurred the edges and did worse).
  cv::Mat image;
  cv::medianBlur(bgr(roi), image, 3);
  const bool has_fg = cv::countNonZero((labels == cv::GC_FGD) | (labels == cv::GC_PR_FGD)) > 0;
  const bool has_bg = cv::countNonZero((labels == cv::GC_BGD) | (labels == cv::GC_PR_BGD)) > 0;
  cv::Mat out = cv::Mat::zeros(bgr.size(), CV_8UC1);
  if (!has_fg) return out;
  if (has_bg && iterations > 0) {
    cv::Mat bgd_model, fgd_model;
    // GrabCut seeds its colour models with k-means from cv::theRNG(): reset it so the same photo
    // always gives the same mask, whatever ran before on this thread.
    cv::theRNG().state = 0x12345678;
    cv::grabCut(image, labels, cv::Rect(), bgd_model, fgd_model, iterations, cv::GC_INIT_WITH_MASK);
  }
  cv::Mat foreground = (labels == cv::GC_FGD) | (labels == cv::GC_PR_FGD);
  foreground.copyTo(out(roi));
  return out;
}

void check_photo(const cv::Mat& bgr, const Camera& camera) {
  if (bgr.empty() || bgr.type() != CV_8UC3 || bgr.cols != camera.width() || bgr.rows != camera.height()) {
    throw Error(fmt::format("The photo to segment is {}x{} with {} channels but its camera is {}x{}; pass the 8-bit "
                            "colour image the camera was registered with.",
                            bgr.cols, bgr.rows, bgr.channels(), camera.width(), camera.height()));
  }
}

// Everything one view's board cues give, before any other view is consulted.
struct ViewCues {
  PixelRays rays;
  ExpectedBoard expected;
  PhotometricFit fit;
  cv::Mat gray;
  cv::Mat verdicts;
};

ViewCues view_cues(const cv::Mat& bgr, const Camera& camera, const Eigen::Isometry3d& camera_from_world,
                   const BoardAppearance& board, const CaptureVolume& volume, const SilhouetteOptions& options) {
  check_photo(bgr, camera);
  ViewCues cues;
  cues.rays = trace_pixel_rays(camera, camera_from_world, volume);
  cues.expected = expected_board(board, cues.rays);
  cv::cvtColor(bgr, cues.gray, cv::COLOR_BGR2GRAY);
  cues.fit = fit_board_photometry(cues.gray, cues.expected, cues.rays, options);
  cues.verdicts = board_verdicts(cues.gray, cues.expected, cues.fit, options);
  return cues;
}

Silhouette segment_with_cues(const cv::Mat& bgr, const ViewCues& cues, const cv::Mat& bound, const SilhouetteOptions& options) {
  Silhouette result;
  const cv::Mat seeds = silhouette_seeds(cues.verdicts, cues.rays, options, bound);
  cv::Rect search = cv::boundingRect(cues.rays.in_volume);
  if (!bound.empty()) search &= cv::boundingRect(bound);
  if (search.area() == 0) {
    result.mask = cv::Mat::zeros(bgr.size(), CV_8UC1);
    result.note = "The capture volume is not in this view; check the camera pose or the volume.";
    return result;
  }
  // A margin of definite background round the search area gives GrabCut its background colours.
  const int pad = 16;
  const cv::Rect roi = (search + cv::Size(2 * pad, 2 * pad) - cv::Point(pad, pad)) & cv::Rect(0, 0, bgr.cols, bgr.rows);
  cv::Mat mask = grabcut_mask(bgr, seeds, roi, options.grabcut_iterations);
  mask.setTo(0, cues.rays.in_volume == 0);
  mask = without_specks(mask, options.min_component_fraction);
  if (options.dilate_px > 0) {
    const int size = 2 * options.dilate_px + 1;
    cv::dilate(mask, mask, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(size, size)));
    mask.setTo(0, cues.rays.in_volume == 0);
  }
  result.mask = mask;
  result.doubt = doubtful_background(mask, cues.verdicts, cues.expected, cues.rays, options);
  const SilhouetteEvidence evidence = gather_evidence(mask, cues.verdicts, cues.expected, cues.fit, cues.rays);
  result.confidence = silhouette_confidence(evidence, options, result.note);
  return result;
}

}  // namespace

Silhouette segment_silhouette(const cv::Mat& bgr, const Camera& camera, const Eigen::Isometry3d& camera_from_world,
                              const BoardAppearance& board, const CaptureVolume& volume, const SilhouetteOptions& options) {
  const ViewCues cues = view_cues(bgr, camera, camera_from_world, board, volume, options);
  return segment_with_cues(bgr, cues, cv::Mat(), options);
}

std::vector<Silhouette> segment_silhouettes(const std::vector<SilhouetteView>& views, const BoardAppearance& board,
                                            const CaptureVolume& volume, const SilhouetteOptions& options) {
  std::vector<ViewCues> cues;
  std::vector<ViewEvidence> evidence;
  cues.reserve(views.size());
  for (const SilhouetteView& view : views) {
    cues.push_back(view_cues(view.bgr, view.camera, view.camera_from_world, board, volume, options));
  }
  std::vector<PixelRays> rays;
  std::vector<cv::Mat> verdicts;
  for (const ViewCues& c : cues) {
    rays.push_back(c.rays);
    verdicts.push_back(c.verdicts);
  }
  for (std::size_t i = 0; i < views.size(); ++i) {
    evidence.push_back(ViewEvidence{&views[i].camera, views[i].camera_from_world, verdicts[i]});
  }
  const std::vector<cv::Mat> support = object_support(evidence, volume, options);
  mark_table_pixels(views, rays, verdicts, options, support);
  for (std::size_t i = 0; i < views.size(); ++i) {
    cues[i].verdicts = verdicts[i];
    evidence[i].verdicts = cues[i].verdicts;
  }
  const std::vector<cv::Mat> bounds = object_bounds(evidence, volume, options);
  std::vector<Silhouette> silhouettes;
  for (std::size_t i = 0; i < views.size(); ++i) {
    silhouettes.push_back(segment_with_cues(views[i].bgr, cues[i], bounds.empty() ? cv::Mat() : bounds[i], options));
  }
  return silhouettes;
}

}  // namespace ttool::mesh
