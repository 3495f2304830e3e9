#pragma once
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

// Fiducial boards that give a photogrammetry model its metric scale (docs/formats/board.md).
//
// Board frame: the origin is the top-left outer corner of the board as printed (the corner of
// the chessboard for charuco, of the grid of cells for apriltag-grid), x runs right along the
// columns, y runs down the page along the rows, and z = x × y points into the board, so the
// board plane is z = 0 and a camera looking at the printed side sees it with OpenCV-like axes.
// All lengths are millimetres.
namespace ttool::scale {

enum class BoardLayout {
  Charuco,       // OpenCV ChArUco: a chessboard with ArUco markers in its white squares
  AprilTagGrid,  // a grid of tag36h11 tags, one centred in each square cell
};

// "charuco", "apriltag-grid": the names used in board.yaml and on the command line.
std::string_view to_string(BoardLayout layout);
// Throws ttool::Error naming `source` (an option or a file) for an unknown name.
BoardLayout parse_board_layout(std::string_view name, std::string_view source = "--layout");

// The dictionary a layout uses when none is named: DICT_6X6_250 for charuco, tag36h11 for
// apriltag-grid.
std::string default_dictionary(BoardLayout layout);

struct BoardSpec {
  BoardLayout layout = BoardLayout::Charuco;
  int rows = 0;              // squares (charuco) or cells (apriltag-grid) down the page
  int cols = 0;              // squares or cells across the page
  double square_mm = 0.0;    // nominal side of a chessboard square or grid cell
  double marker_mm = 0.0;    // nominal side of a marker's outer black border
  std::string dictionary;    // empty picks default_dictionary(layout)
  // The side of one printed square measured with a caliper; every coordinate of the board is
  // then scaled by measured / nominal, since printers rarely print at exactly 100 %.
  std::optional<double> measured_square_mm;
};

// Corner ids shared by detection, triangulation and board.yaml:
//   a ChArUco chessboard corner keeps OpenCV's charuco id c      -> c           (0 .. 9999)
//   corner k (0 TL, 1 TR, 2 BR, 3 BL as printed) of marker m      -> 10000 + 4 m + k
//   the centre of marker m (scale bars; never on a board list)    -> 20000 + m
inline constexpr int kMarkerCornerIdBase = 10000;
inline constexpr int kMarkerCentreIdBase = 20000;
inline constexpr int kMaxMarkerId = (kMarkerCentreIdBase - kMarkerCornerIdBase) / 4 - 1;
constexpr int marker_corner_id(int marker_id, int k) { return kMarkerCornerIdBase + 4 * marker_id + k; }
constexpr int marker_centre_id(int marker_id) { return kMarkerCentreIdBase + marker_id; }
constexpr bool is_marker_corner_id(int id) { return id >= kMarkerCornerIdBase && id < kMarkerCentreIdBase; }

struct BoardMarker {
  int id = 0;
  std::array<Eigen::Vector3d, 4> corners_mm;  // TL, TR, BR, BL as printed (board frame)
};

struct BoardPoint {
  int id = 0;  // corner id (see above)
  Eigen::Vector3d position_mm = Eigen::Vector3d::Zero();
};

struct Board {
  BoardSpec spec;                 // dictionary filled in; measured_square_mm as given
  double scale_correction = 1.0;  // measured / nominal square; 1 when not measured
  Eigen::Vector2d size_mm = Eigen::Vector2d::Zero();  // outer extent (cols, rows) x square, corrected
  std::vector<BoardMarker> markers;                    // by increasing id
  std::vector<BoardPoint> chessboard_corners;          // charuco only, by increasing id

  // Every corner of the board, chessboard corners first, then marker corners, by id.
  std::vector<BoardPoint> all_corners() const;
  const BoardMarker* find_marker(int marker_id) const;
};

// Lays out the board of `spec`, checking it: positive sizes, a marker that fits its square with a
// quiet zone, enough markers in the dictionary. Throws ttool::Error naming the field and the fix.
Board make_board(const BoardSpec& spec);

}  // namespace ttool::scale
