// How far to trust a mask. The board is the only witness: where the page is visible around and
// behind the object, a good mask leaves behind pixels that all follow the print and takes in
// pixels that break it. A mask that swallows board-looking pixels, or leaves object-looking pixels
// outside, disagrees with its own evidence.
#include "silhouette_confidence.hpp"

#include <fmt/format.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <vector>

namespace ttool::mesh {

SilhouetteEvidence gather_evidence(const cv::Mat& mask, const cv::Mat& verdicts, const ExpectedBoard& expected,
                                   const PhotometricFit& fit, const PixelRays& rays) {
  SilhouetteEvidence e;
  double volume_on_page = 0.0, board_in_mask = 0.0, unexplained = 0.0;
  for (int v = 0; v < mask.rows; ++v) {
    const auto* m = mask.ptr<std::uint8_t>(v);
    const auto* s = verdicts.ptr<std::uint8_t>(v);
    const auto* page = expected.on_page.ptr<std::uint8_t>(v);
    const auto* inside = rays.in_volume.ptr<std::uint8_t>(v);
    for (int u = 0; u < mask.cols; ++u) {
      if (!inside[u]) continue;
      e.volume_pixels += 1.0;
      if (m[u]) e.mask_pixels += 1.0;
      if (!page[u]) continue;
      volume_on_page += 1.0;
      if (m[u]) {
        e.mask_on_page += 1.0;
        if (s[u] == kBoard) board_in_mask += 1.0;
      } else {
        e.background_on_page += 1.0;
        if (s[u] == kObject) unexplained += 1.0;
      }
    }
  }
  e.page_share = e.volume_pixels > 0 ? volume_on_page / e.volume_pixels : 0.0;
  e.board_in_mask = e.mask_on_page > 0 ? board_in_mask / e.mask_on_page : 0.0;
  e.unexplained_background = e.background_on_page > 0 ? unexplained / e.background_on_page : 1.0;
  e.photometric_fit = fit.explained_fraction;
  std::vector<float> contrast;
  for (int v = 0; v < mask.rows; ++v) {
    const auto* page = expected.on_page.ptr<std::uint8_t>(v);
    const auto* c = fit.contrast.ptr<float>(v);
    for (int u = 0; u < mask.cols; ++u) {
      if (page[u]) contrast.push_back(c[u]);
    }
  }
  if (!contrast.empty()) {
    std::nth_element(contrast.begin(), contrast.begin() + static_cast<std::ptrdiff_t>(contrast.size() / 2), contrast.end());
    e.page_contrast = contrast[contrast.size() / 2];
  }
  return e;
}

double silhouette_confidence(const SilhouetteEvidence& e, const SilhouetteOptions& options, std::string& note) {
  note.clear();
  if (e.volume_pixels <= 0.0) {
    note = "The capture volume is not in this view; check the camera pose or the volume.";
    return 0.0;
  }
  if (e.mask_pixels <= 0.0) {
    note = "Nothing stands above the board in this view; the tool may be out of frame or hidden.";
    return 0.0;
  }
  const double page_term = std::clamp(e.page_share / std::max(options.min_page_fraction, 1e-6), 0.0, 1.0);
  // A flat or washed-out page fits any prediction: paper and ink must be told apart first.
  const double contrast_term = std::clamp((e.page_contrast - 15.0) / 30.0, 0.0, 1.0);
  const double fit_term = std::clamp((e.photometric_fit - 0.3) / 0.5, 0.0, 1.0) * contrast_term;
  const double background_term = std::clamp(1.0 - 4.0 * e.unexplained_background, 0.0, 1.0);
  const double mask_term = std::clamp(1.0 - 2.0 * e.board_in_mask, 0.0, 1.0);
  const double confidence = page_term * fit_term * background_term * mask_term;
  if (confidence < 0.5) {
    const double worst = std::min({page_term, fit_term, background_term, mask_term});
    if (worst == page_term) {
      note = fmt::format("Only {:.0f}% of the capture volume's view lies on the page, so the board cannot vouch for "
                         "this mask; take the photo with more of the board in frame.", 100.0 * e.page_share);
    } else if (worst == fit_term) {
      note = fmt::format("The page matches its print in only {:.0f}% of its pixels at a paper-to-ink contrast of {:.0f} "
                         "levels (glare, a covered board or a wrong pose); check the board and the camera.",
                         100.0 * e.photometric_fit, e.page_contrast);
    } else if (worst == background_term) {
      note = fmt::format("{:.0f}% of the board left outside the mask does not look like the print (a shadow or a "
                         "second object); check the mask.", 100.0 * e.unexplained_background);
    } else {
      note = fmt::format("{:.0f}% of the mask looks like the printed board; the mask likely spills onto the board.",
                         100.0 * e.board_in_mask);
    }
  }
  return confidence;
}

}  // namespace ttool::mesh
