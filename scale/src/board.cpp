#include "ttool/scale/board.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "ttool/core/error.hpp"
#include "ttool/scale/marker_codes.hpp"

namespace ttool::scale {

std::string_view to_string(BoardLayout layout) {
  return layout == BoardLayout::Charuco ? "charuco" : "apriltag-grid";
}

BoardLayout parse_board_layout(std::string_view name, std::string_view source) {
  if (name == "charuco") return BoardLayout::Charuco;
  if (name == "apriltag-grid") return BoardLayout::AprilTagGrid;
  throw Error(fmt::format("{} `{}` is not a board layout; use charuco or apriltag-grid.", source, name));
}

std::string default_dictionary(BoardLayout layout) {
  return layout == BoardLayout::Charuco ? "DICT_6X6_250" : "tag36h11";
}

std::vector<BoardPoint> Board::all_corners() const {
  std::vector<BoardPoint> corners = chessboard_corners;
  for (const BoardMarker& marker : markers) {
    for (int k = 0; k < 4; ++k) corners.push_back({marker_corner_id(marker.id, k), marker.corners_mm[k]});
  }
  return corners;
}

const BoardMarker* Board::find_marker(int marker_id) const {
  auto it = std::lower_bound(markers.begin(), markers.end(), marker_id,
                             [](const BoardMarker& m, int id) { return m.id < id; });
  return it != markers.end() && it->id == marker_id ? &*it : nullptr;
}

namespace {

bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

void check_spec(const BoardSpec& spec) {
  const int min_squares = spec.layout == BoardLayout::Charuco ? 2 : 1;
  if (spec.rows < min_squares || spec.cols < min_squares || spec.rows > 200 || spec.cols > 200) {
    throw Error(fmt::format("the board has {} rows and {} cols; give --rows and --cols (rows, cols in board.yaml) "
                            "between {} and 200.",
                            spec.rows, spec.cols, min_squares));
  }
  if (!positive_finite(spec.square_mm) || !positive_finite(spec.marker_mm)) {
    throw Error(fmt::format("the square ({} mm) and marker ({} mm) sizes must be positive; give --square and --marker "
                            "(square_mm, marker_mm in board.yaml) in millimetres.",
                            spec.square_mm, spec.marker_mm));
  }
  if (spec.measured_square_mm && (!positive_finite(*spec.measured_square_mm) ||
                                  std::abs(*spec.measured_square_mm / spec.square_mm - 1.0) > 0.2)) {
    throw Error(fmt::format("--measured-square {} mm is not within 20 % of the nominal square {} mm; measure the side "
                            "of one printed square with a caliper and give it in millimetres.",
                            *spec.measured_square_mm, spec.square_mm));
  }
  const bool apriltag = is_apriltag_dictionary(spec.dictionary);
  if ((spec.layout == BoardLayout::AprilTagGrid) != apriltag) {
    throw Error(fmt::format("--dict {} does not fit the {} layout; use {} (or leave --dict out).", spec.dictionary,
                            to_string(spec.layout), spec.layout == BoardLayout::Charuco ? "a DICT_* ArUco dictionary"
                                                                                       : "tag36h11"));
  }
  // A marker needs a white quiet zone one bit cell wide between its border and anything black.
  const int cells = marker_bits(spec.dictionary, 0).cells;
  const double cell_mm = spec.marker_mm / cells;
  if ((spec.square_mm - spec.marker_mm) / 2.0 < cell_mm * (1.0 - 1e-9)) {
    throw Error(fmt::format("--marker {} mm leaves no white quiet zone in a {} mm square; make the marker at most {:.4g} "
                            "mm (the square minus one bit cell on each side).",
                            spec.marker_mm, spec.square_mm, spec.square_mm * cells / (cells + 2.0)));
  }
}

int marker_count(const BoardSpec& spec) {
  return spec.layout == BoardLayout::Charuco ? spec.rows * spec.cols / 2 : spec.rows * spec.cols;
}

BoardMarker square_marker(int id, double x0, double y0, double side) {
  BoardMarker m;
  m.id = id;
  m.corners_mm = {Eigen::Vector3d(x0, y0, 0), Eigen::Vector3d(x0 + side, y0, 0),
                  Eigen::Vector3d(x0 + side, y0 + side, 0), Eigen::Vector3d(x0, y0 + side, 0)};
  return m;
}

}  // namespace

Board make_board(const BoardSpec& input) {
  Board board;
  board.spec = input;
  if (board.spec.dictionary.empty()) board.spec.dictionary = default_dictionary(input.layout);
  const BoardSpec& spec = board.spec;
  dictionary_size(spec.dictionary, "--dict");  // names the option for an unknown dictionary
  check_spec(spec);
  const int needed = marker_count(spec);
  const int available = dictionary_size(spec.dictionary);
  if (needed > available || needed - 1 > kMaxMarkerId) {
    throw Error(fmt::format("a {}x{} {} board needs {} markers but {} has {}; use fewer rows or cols, or a larger "
                            "dictionary.",
                            spec.rows, spec.cols, to_string(spec.layout), needed, spec.dictionary, available));
  }
  board.scale_correction = spec.measured_square_mm ? *spec.measured_square_mm / spec.square_mm : 1.0;
  const double square = spec.square_mm * board.scale_correction;
  const double marker = spec.marker_mm * board.scale_correction;
  const double inset = (square - marker) / 2.0;
  board.size_mm = Eigen::Vector2d(spec.cols * square, spec.rows * square);

  if (spec.layout == BoardLayout::Charuco) {
    // OpenCV's CharucoBoard::create: the top-left square is black, markers fill the white
    // squares row by row, and chessboard corner c sits at the inner corner (c % (cols-1) + 1,
    // c / (cols-1) + 1) squares from the origin.
    int id = 0;
    for (int r = 0; r < spec.rows; ++r) {
      for (int c = 0; c < spec.cols; ++c) {
        if ((r + c) % 2 == 1) board.markers.push_back(square_marker(id++, c * square + inset, r * square + inset, marker));
      }
    }
    const int inner_cols = spec.cols - 1;
    for (int i = 0; i < inner_cols * (spec.rows - 1); ++i) {
      board.chessboard_corners.push_back({i, Eigen::Vector3d((i % inner_cols + 1) * square, (i / inner_cols + 1) * square, 0)});
    }
  } else {
    for (int r = 0; r < spec.rows; ++r) {
      for (int c = 0; c < spec.cols; ++c) {
        board.markers.push_back(square_marker(r * spec.cols + c, c * square + inset, r * square + inset, marker));
      }
    }
  }
  return board;
}

}  // namespace ttool::scale
