#pragma once
#include <filesystem>
#include <string>
#include <string_view>

#include "ttool/scale/board.hpp"

// board.yaml: a board's layout and every corner's coordinates in mm (docs/formats/board.md).
namespace ttool::scale {

// Deterministic text: the same board gives the same bytes. Coordinates are written rounded to
// 1e-9 mm, so a board read back equals the original to that precision.
std::string to_board_yaml(const Board& board);
// Reads the layout fields and checks them as make_board does; the corner coordinates are taken
// from the text as written. `source` names the text (its file) in every ttool::Error.
Board parse_board_yaml(const std::string& text, std::string_view source);
Board read_board_yaml(const std::filesystem::path& path);
void write_board_yaml(const Board& board, const std::filesystem::path& path);

}  // namespace ttool::scale
