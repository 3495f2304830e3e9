#include <fmt/format.h>

#include <algorithm>

#include "number_text.hpp"
#include "ttool/core/error.hpp"
#include "ttool/scale/board_print.hpp"
#include "ttool/scale/marker_codes.hpp"

namespace ttool::scale {

namespace {

Board nominal_board(const Board& board) {
  BoardSpec spec = board.spec;
  spec.measured_square_mm.reset();
  return make_board(spec);
}

// One rectangle per run of black cells in each row: the same geometry as one per cell, without
// the hairline seams viewers draw between touching rectangles.
void add_marker(const BoardMarker& marker, const MarkerBits& bits, std::vector<BlackRect>& out) {
  const Eigen::Vector3d& origin = marker.corners_mm[0];
  const double side = marker.corners_mm[1].x() - origin.x();
  for (int r = 0; r < bits.cells; ++r) {
    int c = 0;
    while (c < bits.cells) {
      if (!bits.is_black(r, c)) {
        ++c;
        continue;
      }
      const int start = c;
      while (c < bits.cells && bits.is_black(r, c)) ++c;
      // Edges from cell indices, not by accumulation, so shared edges are bit-identical.
      const double x0 = origin.x() + side * start / bits.cells;
      const double x1 = origin.x() + side * c / bits.cells;
      const double y0 = origin.y() + side * r / bits.cells;
      const double y1 = origin.y() + side * (r + 1) / bits.cells;
      out.push_back({x0, y0, x1 - x0, y1 - y0});
    }
  }
}

}  // namespace

BoardArtwork board_artwork(const Board& measured_or_nominal, double margin_mm) {
  if (!(margin_mm >= 0.0) || margin_mm > 1000.0) {
    throw Error(fmt::format("--margin {} mm is not between 0 and 1000 mm; give the white margin around the board in "
                            "millimetres.",
                            margin_mm));
  }
  const Board board = nominal_board(measured_or_nominal);
  const BoardSpec& spec = board.spec;
  BoardArtwork art;
  art.board_size_mm = board.size_mm;
  art.margin_mm = margin_mm;
  art.page_size_mm = board.size_mm + Eigen::Vector2d::Constant(2.0 * margin_mm);
  if (spec.layout == BoardLayout::Charuco) {
    for (int r = 0; r < spec.rows; ++r) {
      for (int c = 0; c < spec.cols; ++c) {
        if ((r + c) % 2 == 0) art.black.push_back({c * spec.square_mm, r * spec.square_mm, spec.square_mm, spec.square_mm});
      }
    }
  }
  for (const BoardMarker& marker : board.markers) add_marker(marker, marker_bits(spec.dictionary, marker.id), art.black);
  art.caption = fmt::format(
      "ttool board: {} {} cols x {} rows, square {} mm, marker {} mm, {}. Print at 100 % (actual size), then measure "
      "one square with a caliper: ttool board ... --measured-square MM",
      to_string(spec.layout), spec.cols, spec.rows, detail::number_text(spec.square_mm, 6),
      detail::number_text(spec.marker_mm, 6), spec.dictionary);
  // Helvetica averages about 0.55 em a character; the caption fits the page width and sits in
  // the bottom margin, or is left out.
  const double fit_width = 0.9 * art.page_size_mm.x() / (0.55 * static_cast<double>(art.caption.size()));
  const double font = std::min(2.5, fit_width);
  if (font >= 1.0 && margin_mm >= 2.5 * font) {
    art.caption_font_mm = font;
    art.caption_baseline_mm = {margin_mm, margin_mm + board.size_mm.y() + 0.5 * margin_mm + 0.35 * font};
  }
  return art;
}

}  // namespace ttool::scale
