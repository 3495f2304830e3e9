#pragma once
// Tool-head silhouettes from metric cameras (docs/silhouettes.md). The board frame is the world:
// x right, y down the page, z into the board, millimetres; the tool stands at z < 0.
//
// The segmenter knows what the printed board looks like and where every camera is, so for each
// pixel whose ray lands on the page it predicts the luminance the photo should show there. Pixels
// that break that prediction, inside the projection of the capture volume, seed the object; pixels
// that keep it (or lie outside the volume's projection) seed the background; GrabCut settles the
// rest with colour models and edges.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "ttool/core/camera.hpp"

namespace ttool::mesh {

// The printed board as the segmenter sees it: an 8-bit grey raster of the page and where board
// points land on it. scan/ fills this from scale::render_board_raster:
// pixel = origin_px + x_mm * pixels_per_mm (the raster's -0.5 is already in origin_px; same for y).
struct BoardAppearance {
  cv::Mat gray;                                         // CV_8UC1, 255 = white paper
  double pixels_per_mm = 0.0;                           // dpi / 25.4
  Eigen::Vector2d origin_px = Eigen::Vector2d::Zero();  // raster pixel of board point (0, 0)
  Eigen::AlignedBox2d page_mm;                          // the printed page (board + margin), board x, y in mm
};

// Where the tool may be, in the board frame (mm; z < 0 is above the board).
struct CaptureVolume {
  Eigen::AlignedBox3d box_mm;
};

struct SilhouetteOptions {
  // Grid of the photometric fit: the page is cut into cells of this size (mm), each with its own
  // paper-white and ink-black level, so uneven light and soft shading do not read as objects.
  double photometric_cell_mm = 24.0;
  // Local window (image pixels, odd) of the texture test: where the printed pattern varies inside
  // the window, the photo must follow it (normalised cross-correlation) for the pixel to be board.
  int texture_window_px = 7;
  // Correlation at or above which a textured pixel is board (lit or in a shadow).
  double board_correlation = 0.6;
  // Correlation at or below which a textured pixel is object.
  double object_correlation = 0.2;
  // Residual against the fitted prediction, as a fraction of the local white-black contrast:
  // below `board_residual` a pixel keeps the prediction (board); above `object_residual` it breaks it.
  double board_residual = 0.12;
  double object_residual = 0.3;
  // GrabCut refinement on the crop round the projected capture volume.
  int grabcut_iterations = 3;
  // The mask may be grown by this many pixels at the end (a visual hull only removes, so a missing
  // tool pixel costs more than an extra one); 0 keeps GrabCut's boundary, which is within a pixel.
  int dilate_px = 0;
  // Several views (segment_silhouettes): voxels of this size (mm) fill the capture volume and a
  // voxel is empty once `prior_min_vetoes` views see the printed board, unobstructed, through all
  // of its footprint. What survives, projected, bounds the object in every view; this is what
  // separates the tool from the table where it is seen beyond the page.
  double prior_voxel_mm = 3.0;
  int prior_min_vetoes = 2;
  // The projected bound is grown by this many pixels before it confines GrabCut.
  int prior_margin_px = 3;
  // Page-seen support (object_support): voxels of this size (mm) that at least `support_min_views`
  // views see breaking the print, and fewer than `prior_min_vetoes` see the print through, may hold
  // the object; the table test does not call a pixel whose ray crosses one table. 0 turns it off.
  double support_voxel_mm = 2.0;
  int support_min_views = 5;
  // The table test (mark_table_pixels): how many nearby views look at each table point, how many
  // must agree, and the largest colour difference (8-bit levels, per channel, after a Gaussian
  // blur of `table_blur_px`) that still counts as the same colour.
  int table_views = 4;
  int table_min_agreeing_views = 2;
  double table_colour_tolerance = 10.0;
  // The same test where the page-seen support disputes it: only a match within this is table.
  double disputed_table_tolerance = 2.0;
  double table_blur_px = 1.5;
  // The table test's views may agree because they all look through the same uniform face of the
  // tool at the table point behind it. With this on, an off-page pixel is table only when its
  // colour is near one that the view shows of the table where nothing can stand (off the page,
  // outside the capture volume's projection, near the page; table_colours.hpp).
  bool learn_table_colours = true;
  // Off the page and inside the multi-view bound, a pixel the table test found blocked is
  // definite object when no table pixel lies within this many pixels; nearer ones are left to
  // GrabCut, whose colour models give a dark flight edge to a dark table (3 px + a 1 px erosion,
  // until session 15, kept every flight edge of an auger from being definite: IoU 0.64).
  int table_margin_px = 2;
  // Background pixels within this many pixels of the mask whose label rests on colour alone
  // (unpatterned print the photo matches, or no verdict at all) are marked doubtful
  // (Silhouette::doubt): a dark tool over black ink reads as ink. 0 marks none.
  int doubt_band_px = 12;
  // Connected parts smaller than this fraction of the largest part are dropped as specks.
  double min_component_fraction = 0.02;
  // Below this share of the volume's projection seen on the page the board cannot vouch for the
  // mask: confidence drops towards 0.
  double min_page_fraction = 0.2;
};

struct Silhouette {
  cv::Mat mask;             // CV_8UC1, 255 = tool head (and whatever else stands in the volume, e.g. the stand), 0 = background
  double confidence = 0.0;  // 0..1 (docs/silhouettes.md): how much to trust this mask; low = likely wrong
  std::string note;         // one sentence when confidence is low: why
  // CV_8UC1, 255 = a background pixel near the mask that only its colour puts there (docs/silhouettes.md,
  // "Doubtful background"); the carving needs more views to agree before such pixels carve.
  cv::Mat doubt;
};

// Segments what stands above the board, inside `volume`, in one photo. `bgr` is CV_8UC3 of the
// camera's size (ttool::Error otherwise). Deterministic: the same inputs give the same mask.
Silhouette segment_silhouette(const cv::Mat& bgr, const Camera& camera, const Eigen::Isometry3d& camera_from_world,
                              const BoardAppearance& board, const CaptureVolume& volume,
                              const SilhouetteOptions& options = {});

// A suggested capture volume: the column above the printed board footprint up to `height_mm`,
// shrunk by a 2 mm margin on every side so the page edge itself is not in it.
CaptureVolume default_capture_volume(const BoardAppearance& board, double height_mm = 350.0);

// Reads a user-supplied mask (any 8-bit image; > 127 = tool) and checks its size against the camera;
// ttool::Error naming the file otherwise. Returns CV_8UC1 with 0 / 255.
cv::Mat read_user_mask(const std::filesystem::path& file, const Camera& camera);

// Saved masks: DIR/<name>.png (8-bit grey, 0 / 255) per image and DIR/silhouettes.json with each
// image's confidence and note (docs/silhouettes.md). Every file is written atomically and the
// bytes depend only on the inputs. `names` and `silhouettes` run in parallel; a name may hold '/'
// (sub-folders are created).
void write_silhouettes(const std::filesystem::path& dir, const std::vector<std::string>& names,
                       const std::vector<Silhouette>& silhouettes);

// One registered photo of a capture.
struct SilhouetteView {
  cv::Mat bgr;  // CV_8UC3, the camera's size
  Camera camera = Camera::pinhole(1, 1, 1.0, 1.0, 0.0, 0.0);
  Eigen::Isometry3d camera_from_world = Eigen::Isometry3d::Identity();
};

// Segments every view of a capture, each bounded by what the board cues of all views leave of the
// capture volume (SilhouetteOptions::prior_voxel_mm). Same order as `views`; deterministic.
std::vector<Silhouette> segment_silhouettes(const std::vector<SilhouetteView>& views, const BoardAppearance& board,
                                            const CaptureVolume& volume, const SilhouetteOptions& options = {});

// --- the cues, exposed for tests and for the HTML report -------------------------------------

// Per image pixel: where its ray meets the board plane z = 0 (board mm; NaN where the ray misses
// it or points away), and whether the ray passes through the capture volume.
struct PixelRays {
  cv::Mat board_xy;   // CV_32FC2
  cv::Mat in_volume;  // CV_8UC1, 255 where the ray crosses volume.box_mm in front of the camera
};
PixelRays trace_pixel_rays(const Camera& camera, const Eigen::Isometry3d& camera_from_world, const CaptureVolume& volume);

// The board as this camera should see it: luminance 0..1 of the page (0 = ink, 1 = paper) at every
// pixel whose ray lands on the page, blurred to the camera's footprint; `on_page` marks those pixels.
struct ExpectedBoard {
  cv::Mat luminance;  // CV_32FC1
  cv::Mat on_page;    // CV_8UC1
};
ExpectedBoard expected_board(const BoardAppearance& board, const PixelRays& rays);

// Robust per-cell fit of observed = black + (white - black) * expected on the page, returned as a
// prediction per pixel (0..255 grey levels), the local contrast (white - black) and the share of
// page pixels the fit explains (|residual| < board_residual * contrast).
struct PhotometricFit {
  cv::Mat predicted;  // CV_32FC1, grey levels; 0 off the page
  cv::Mat contrast;   // CV_32FC1, grey levels; 0 off the page
  double explained_fraction = 0.0;
  int fitted_cells = 0;
};
PhotometricFit fit_board_photometry(const cv::Mat& gray, const ExpectedBoard& expected, const PixelRays& rays,
                                    const SilhouetteOptions& options);

// What the board says about each pixel (CV_8UC1 of these codes).
enum BoardVerdict : std::uint8_t {
  kOffPage = 0,    // the ray misses the page: no evidence
  kBoard = 1,      // follows the print (lit or in shadow): the ray reaches the board unobstructed
  kObject = 2,     // breaks the print: something is in front of the board
  kDarker = 3,     // darker than the print with no texture to tell: an object or a shadow
  kUndecided = 4,  // between the thresholds
  kTable = 5,      // off the page, but other views see the same colour where the ray meets the plane z = 0:
                   // the table, unobstructed (mark_table_pixels)
  kShadow = 6,     // on the page and darker than the print, but other views see the same colour at the same
                   // board point: the board in a shadow, unobstructed (mark_table_pixels)
  kTableColoured = 7,  // off the page with the table's colour, but its ray crosses space that the views seeing it
                       // on the page call object (object_support): probably object, GrabCut decides
};
cv::Mat board_verdicts(const cv::Mat& gray, const ExpectedBoard& expected, const PhotometricFit& fit,
                       const SilhouetteOptions& options);

// The seed labels GrabCut starts from, cv::GC_BGD / GC_FGD / GC_PR_BGD / GC_PR_FGD per pixel.
// `bound` (optional, CV_8UC1): where the object can be at all; outside it every pixel is background,
// inside it pixels off the page are probably object.
cv::Mat silhouette_seeds(const cv::Mat& verdicts, const PixelRays& rays, const SilhouetteOptions& options,
                         const cv::Mat& bound = cv::Mat());

// The background pixels of `mask` within `options.doubt_band_px` of it that no pattern vouches for:
// board verdicts from the residual alone where the print is unpatterned over the texture window
// (a dark tool over black ink, a bright one over white paper), and the undecided, darker and
// table-coloured pixels GrabCut gave to the background. Pixels whose rays miss the volume are never
// doubtful. CV_8UC1, 255 = doubtful.
cv::Mat doubtful_background(const cv::Mat& mask, const cv::Mat& verdicts, const ExpectedBoard& expected,
                            const PixelRays& rays, const SilhouetteOptions& options);

// Off the page the board is silent, but the table it lies on is a plane too: a pixel whose ray
// meets z = 0 at a point that at least `table_min_agreeing_views` of the `table_views` nearest
// other views see in the same colour (within `table_colour_tolerance`) sees the table itself.
// Such kOffPage pixels become kTable. The same test on the page tells a shadow on plain paper from
// an object: a kDarker pixel whose board point the other views see alike becomes kShadow.
// `rays[i]` and `verdicts[i]` belong to `views[i]`.
// `support` (optional, one CV_8UC1 per view, from object_support): an off-page pixel it covers
// is kTable only when its views also agree within `disputed_table_tolerance`; a looser match makes
// it kTableColoured.
void mark_table_pixels(const std::vector<SilhouetteView>& views, const std::vector<PixelRays>& rays,
                       std::vector<cv::Mat>& verdicts, const SilhouetteOptions& options,
                       const std::vector<cv::Mat>& support = {});

// The multi-view bound: per view, the pixels whose rays may meet the object (CV_8UC1, 255), from
// each view's verdicts and rays (docs/silhouettes.md, "Multi-view bound").
struct ViewEvidence {
  const Camera* camera = nullptr;
  Eigen::Isometry3d camera_from_world = Eigen::Isometry3d::Identity();
  cv::Mat verdicts;
};
std::vector<cv::Mat> object_bounds(const std::vector<ViewEvidence>& views, const CaptureVolume& volume,
                                   const SilhouetteOptions& options);

// Page-seen support: per view, the pixels whose rays cross a voxel that the views seeing it on the
// page call object (CV_8UC1, 255; docs/silhouettes.md, step 5). Run on the board verdicts, before
// the table test; empty when `support_min_views` is 0.
std::vector<cv::Mat> object_support(const std::vector<ViewEvidence>& views, const CaptureVolume& volume,
                                    const SilhouetteOptions& options);

}  // namespace ttool::mesh
