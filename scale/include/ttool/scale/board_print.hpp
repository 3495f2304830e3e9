#pragma once
#include <Eigen/Core>
#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "ttool/scale/board.hpp"

// Printable boards at exact physical size: PNG (with its DPI), SVG (mm) and PDF (points).
// Printouts always carry the nominal design: a measured square corrects board.yaml, not the print.
namespace ttool::scale {

struct PrintOptions {
  double margin_mm = 10.0;  // white margin around the board on every side (holds the caption)
  double dpi = 600.0;       // PNG resolution
};

// An axis-aligned black rectangle in the board frame (mm, y down the page).
struct BlackRect {
  double x = 0.0;
  double y = 0.0;
  double width = 0.0;
  double height = 0.0;
};

// The board's black modules (chessboard squares, marker borders and bits; runs of adjacent cells
// in a row merged into one rectangle), its page and a one-line caption.
struct BoardArtwork {
  Eigen::Vector2d board_size_mm = Eigen::Vector2d::Zero();
  double margin_mm = 0.0;
  Eigen::Vector2d page_size_mm = Eigen::Vector2d::Zero();  // board + 2 margins
  std::vector<BlackRect> black;
  std::string caption;
  double caption_font_mm = 0.0;  // 0 when the margin has no room for it
  Eigen::Vector2d caption_baseline_mm = Eigen::Vector2d::Zero();  // page frame, y down
};
BoardArtwork board_artwork(const Board& board, double margin_mm);

// The PNG: one 8-bit grey image whose pixels are exactly 25.4 / dpi mm, with the board's origin on
// a pixel edge `origin_px` pixels from the top-left corner. Edges that fall inside a pixel are
// drawn with their exact area coverage, so detected corners land at sub-pixel truth.
struct BoardRaster {
  cv::Mat image;  // CV_8UC1, 255 = white
  double dpi = 0.0;
  int origin_px = 0;
  // The pixel (ttool convention: the top-left pixel's centre is (0, 0)) of a nominal board point.
  Eigen::Vector2d pixel_of(const Eigen::Vector3d& board_mm) const;
};
BoardRaster render_board_raster(const Board& board, const PrintOptions& options);
// PNG bytes with the resolution (pHYs) set to the raster's dpi.
std::string encode_board_png(const BoardRaster& raster);

// SVG in millimetres: width/height in mm and a viewBox with 1 user unit = 1 mm.
std::string to_board_svg(const BoardArtwork& artwork);
// A one-page PDF 1.4 sized to the page in points (1 pt = 25.4 / 72 mm) with the modules as
// filled vector rectangles.
std::string to_board_pdf(const BoardArtwork& artwork);

// Writes board.yaml, board.png, board.svg and board.pdf into `dir` (created when missing).
struct BoardFiles {
  std::filesystem::path yaml, png, svg, pdf;
};
BoardFiles write_board_files(const Board& board, const PrintOptions& options, const std::filesystem::path& dir);

}  // namespace ttool::scale
