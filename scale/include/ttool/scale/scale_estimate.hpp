#pragma once
#include <cstdint>
#include <vector>

#include "ttool/scale/board.hpp"
#include "ttool/scale/similarity.hpp"
#include "ttool/scale/triangulate.hpp"

// The metric scale of a reconstruction, with an uncertainty, from a board or from scale bars.
namespace ttool::scale {

struct ScaleOptions {
  TriangulationOptions triangulation;
  RobustSimilarityOptions similarity;
  int min_corners = 8;             // reliable corners needed to trust a board fit
  int bootstrap_resamples = 1000;
  std::uint64_t bootstrap_seed = 7;
  double confidence = 0.95;
  // Pixel noise assumed for scale-bar covariances when the views give too few degrees of freedom
  // to estimate it (fewer than 20).
  double prior_sigma_px = 0.5;
};

struct ScaleEstimate {
  double mm_per_unit = 0.0;       // the scale: millimetres per SfM unit
  Similarity sfm_to_board;        // board frame (mm, board plane z = 0) = s R x_sfm + t
  double rms_mm = 0.0;            // residual of the corners used, after the fit
  double ci_low = 0.0;            // confidence interval on mm_per_unit
  double ci_high = 0.0;
  double confidence = 0.0;
  int corners_observed = 0;       // distinct board corner ids seen in the photos
  int corners_triangulated = 0;   // triangulated from >= 2 views within the reprojection gate
  int corners_used = 0;           // inliers of the similarity
  std::vector<int> outlier_ids;   // triangulated but rejected by the similarity fit
  std::vector<double> residuals_mm;  // per corner used: distance to its printed position after the fit
  double pixel_sigma = 0.0;       // pooled reprojection noise of the triangulation, px

  // Half the interval's width relative to the scale: a length L measured in the model is
  // uncertain by about L x relative_half_width().
  double relative_half_width() const { return 0.5 * (ci_high - ci_low) / mm_per_unit; }
  double length_error_mm(double length_mm) const { return length_mm * relative_half_width(); }
};

// Triangulated board corners (SfM units, by corner id) against the board layout (mm). The
// bootstrap resamples the inlier corners with replacement and refits the similarity.
ScaleEstimate estimate_scale_from_points(const Board& board, const std::vector<TriangulatedPoint>& points,
                                         const ScaleOptions& options = {});
// Triangulates the board corners seen in the views, then as above. Throws a ttool::Error that says
// how many reliable corners were found, how many are needed and how to get more.
ScaleEstimate estimate_scale_from_board(const Board& board, const std::vector<View>& views,
                                        const ScaleOptions& options = {});

// A known distance between the centres of two markers placed anywhere in the scene (as
// Metashape's scale bars), measured with a ruler or taken from a printed sheet.
struct ScaleBar {
  int marker_a = 0;
  int marker_b = 0;
  double distance_mm = 0.0;
};

struct ScaleBarResult {
  ScaleBar bar;
  double distance_units = 0.0;     // triangulated centre-to-centre distance, SfM units
  double sigma_units = 0.0;        // its standard deviation from the triangulation covariances
  double mm_per_unit = 0.0;        // this bar alone
  double residual_mm = 0.0;        // distance_units x combined scale - distance_mm
};

struct ScaleBarEstimate {
  double mm_per_unit = 0.0;        // inverse-variance weighted over the bars
  double sigma = 0.0;              // standard deviation of mm_per_unit (inflated by the bars' scatter)
  double ci_low = 0.0;
  double ci_high = 0.0;
  double confidence = 0.0;
  double pixel_sigma = 0.0;        // the pixel noise used for the covariances
  std::vector<ScaleBarResult> bars;

  double relative_half_width() const { return 0.5 * (ci_high - ci_low) / mm_per_unit; }
  double length_error_mm(double length_mm) const { return length_mm * relative_half_width(); }
};

// Views carry the markers' corner observations (ids 10000 + 4 m + k, see
// marker_corner_observations). Throws a ttool::Error naming the bar whose markers are not
// triangulated.
ScaleBarEstimate estimate_scale_from_bars(const std::vector<View>& views, const std::vector<ScaleBar>& bars,
                                          const ScaleOptions& options = {});

// The standard normal quantile for a two-sided interval: 1.96 for 0.95.
double two_sided_normal_quantile(double confidence);

}  // namespace ttool::scale
