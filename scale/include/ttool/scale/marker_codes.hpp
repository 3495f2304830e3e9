#pragma once
#include <string>
#include <string_view>
#include <vector>

// The bit patterns of the markers a board can carry: OpenCV's predefined ArUco dictionaries
// (DICT_4X4_50 ... DICT_7X7_1000, DICT_ARUCO_ORIGINAL) and AprilTag's tag36h11.
namespace ttool::scale {

// A marker as printed, inside its outer black border: cells x cells squares, row 0 at the top,
// column 0 at the left, with the marker's corner 0 at the top-left. The quiet zone around the
// border (white, one cell wide at least) is not part of it.
struct MarkerBits {
  int cells = 0;
  std::vector<unsigned char> black;  // row-major, 1 = black
  bool is_black(int row, int col) const { return black[static_cast<std::size_t>(row * cells + col)] != 0; }
};

bool is_apriltag_dictionary(std::string_view name);  // "tag36h11"
// Number of markers in a dictionary; throws ttool::Error naming `source` for an unknown name.
int dictionary_size(std::string_view name, std::string_view source = "--dict");
// The names accepted, for messages and help: "DICT_4X4_50, ..., tag36h11".
std::string known_dictionaries();

// The pattern of marker `id`. ArUco markers come from OpenCV's byte lists with a one-cell border;
// tag36h11 is drawn from AprilTag's code words (bit i of the 36, most significant first, at the
// family's bit_x/bit_y, 1 = white), as AprilTag's own 10 x 10 images without their white ring.
MarkerBits marker_bits(std::string_view dictionary, int id);

}  // namespace ttool::scale
