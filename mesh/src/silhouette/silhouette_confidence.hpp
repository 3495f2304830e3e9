#pragma once
// The evidence a finished mask leaves behind and the confidence made of it (docs/silhouettes.md).
#include <opencv2/core/mat.hpp>
#include <string>

#include "ttool/mesh/silhouette.hpp"

namespace ttool::mesh {

struct SilhouetteEvidence {
  double volume_pixels = 0.0;   // pixels whose ray crosses the capture volume
  double page_share = 0.0;      // of those, the share whose ray lands on the page
  double mask_pixels = 0.0;
  double mask_on_page = 0.0;    // mask pixels whose ray lands on the page (behind the object: board)
  double board_in_mask = 0.0;   // of mask_on_page, the share whose verdict is kBoard (the print seen unobstructed)
  double background_on_page = 0.0;  // page pixels inside the volume's projection left out of the mask
  double unexplained_background = 0.0;  // of those, the share whose verdict is kObject
  double photometric_fit = 0.0;  // PhotometricFit::explained_fraction
  double page_contrast = 0.0;    // median paper-minus-ink level on the page (grey levels)
};

SilhouetteEvidence gather_evidence(const cv::Mat& mask, const cv::Mat& verdicts, const ExpectedBoard& expected,
                                   const PhotometricFit& fit, const PixelRays& rays);

// 0..1, with `note` set to one sentence when the result is below 0.5.
double silhouette_confidence(const SilhouetteEvidence& evidence, const SilhouetteOptions& options, std::string& note);

}  // namespace ttool::mesh
