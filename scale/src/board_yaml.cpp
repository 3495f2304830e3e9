#include "ttool/scale/board_yaml.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>

#include "number_text.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"
#include "ttool/scale/marker_codes.hpp"

namespace ttool::scale {

namespace {

using detail::number_text;

constexpr int kDecimals = 9;  // 1e-9 mm: far below any print or detection error

std::string xyz(const Eigen::Vector3d& p) {
  return fmt::format("[{}, {}, {}]", number_text(p.x(), kDecimals), number_text(p.y(), kDecimals),
                     number_text(p.z(), kDecimals));
}

template <typename T>
T field(const YAML::Node& node, const char* key, std::string_view source) {
  const YAML::Node value = node[key];
  if (!value) throw Error(fmt::format("{} has no `{}`; write it again with `ttool board`.", source, key));
  try {
    return value.as<T>();
  } catch (const YAML::Exception&) {
    throw Error(fmt::format("{}: `{}` is not a valid value; see docs/formats/board.md.", source, key));
  }
}

Eigen::Vector3d point(const YAML::Node& node, std::string_view source, std::string_view what) {
  if (!node.IsSequence() || node.size() != 3) {
    throw Error(fmt::format("{}: {} is not an [x, y, z] point in mm; see docs/formats/board.md.", source, what));
  }
  Eigen::Vector3d p;
  for (int i = 0; i < 3; ++i) {
    try {
      p[i] = node[static_cast<std::size_t>(i)].as<double>();
    } catch (const YAML::Exception&) {
      throw Error(fmt::format("{}: {} has a coordinate that is not a number; see docs/formats/board.md.", source, what));
    }
    if (!std::isfinite(p[i])) {
      throw Error(fmt::format("{}: {} has a coordinate that is not finite; write it again with `ttool board`.", source,
                              what));
    }
  }
  return p;
}

}  // namespace

std::string to_board_yaml(const Board& board) {
  const BoardSpec& s = board.spec;
  std::string out;
  out += "# ttool marker board, docs/formats/board.md. Lengths in millimetres.\n";
  out += "format: ttool-board\nversion: 1\n";
  out += fmt::format("layout: {}\nrows: {}\ncols: {}\n", to_string(s.layout), s.rows, s.cols);
  out += fmt::format("square_mm: {}\nmarker_mm: {}\n", number_text(s.square_mm, kDecimals),
                     number_text(s.marker_mm, kDecimals));
  if (s.measured_square_mm) out += fmt::format("measured_square_mm: {}\n", number_text(*s.measured_square_mm, kDecimals));
  out += fmt::format("scale_correction: {}\n", number_text(board.scale_correction, 12));
  out += fmt::format("dictionary: {}\n", s.dictionary);
  out += fmt::format("size_mm: [{}, {}]\n", number_text(board.size_mm.x(), kDecimals),
                     number_text(board.size_mm.y(), kDecimals));
  out += "frame: origin at the top-left outer corner as printed; x right, y down the page, z into the board\n";
  out += "markers:\n";
  for (const BoardMarker& m : board.markers) {
    out += fmt::format("  - id: {}\n    corner_ids: [{}, {}, {}, {}]\n    corners_mm: [{}, {}, {}, {}]\n", m.id,
                       marker_corner_id(m.id, 0), marker_corner_id(m.id, 1), marker_corner_id(m.id, 2),
                       marker_corner_id(m.id, 3), xyz(m.corners_mm[0]), xyz(m.corners_mm[1]), xyz(m.corners_mm[2]),
                       xyz(m.corners_mm[3]));
  }
  if (s.layout == BoardLayout::Charuco) {
    out += "chessboard_corners:\n";
    for (const BoardPoint& c : board.chessboard_corners) out += fmt::format("  - {{id: {}, xyz_mm: {}}}\n", c.id, xyz(c.position_mm));
  }
  return out;
}

Board parse_board_yaml(const std::string& text, std::string_view source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("{} is not valid YAML (line {}); write it again with `ttool board`.", source, e.mark.line + 1));
  }
  if (!root.IsMap() || field<std::string>(root, "format", source) != "ttool-board") {
    throw Error(fmt::format("{} is not a ttool board file (format: ttool-board); make one with `ttool board`.", source));
  }
  if (field<int>(root, "version", source) != 1) {
    throw Error(fmt::format("{} has a board file version this ttool does not read (1); write it again with `ttool board`.",
                            source));
  }
  BoardSpec spec;
  spec.layout = parse_board_layout(field<std::string>(root, "layout", source), fmt::format("{}: layout", source));
  spec.rows = field<int>(root, "rows", source);
  spec.cols = field<int>(root, "cols", source);
  spec.square_mm = field<double>(root, "square_mm", source);
  spec.marker_mm = field<double>(root, "marker_mm", source);
  spec.dictionary = field<std::string>(root, "dictionary", source);
  if (root["measured_square_mm"]) spec.measured_square_mm = field<double>(root, "measured_square_mm", source);
  Board board;
  try {
    board = make_board(spec);
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", source, e.what()));
  }
  // The coordinates as written win over the layout's: a user may have measured them.
  const YAML::Node markers = root["markers"];
  if (!markers || !markers.IsSequence() || markers.size() != board.markers.size()) {
    throw Error(fmt::format("{} lists {} markers but its layout has {}; write it again with `ttool board`.", source,
                            markers && markers.IsSequence() ? markers.size() : 0, board.markers.size()));
  }
  std::set<int> seen;
  for (std::size_t i = 0; i < markers.size(); ++i) {
    BoardMarker& m = board.markers[i];
    m.id = field<int>(markers[i], "id", source);
    if (m.id < 0 || m.id >= dictionary_size(spec.dictionary) || !seen.insert(m.id).second) {
      throw Error(fmt::format("{}: marker id {} is repeated or not in {}; write it again with `ttool board`.", source,
                              m.id, spec.dictionary));
    }
    const YAML::Node corners = markers[i]["corners_mm"];
    if (!corners || !corners.IsSequence() || corners.size() != 4) {
      throw Error(fmt::format("{}: marker {} does not have 4 corners_mm; write it again with `ttool board`.", source, m.id));
    }
    for (int k = 0; k < 4; ++k) m.corners_mm[k] = point(corners[static_cast<std::size_t>(k)], source, fmt::format("marker {} corner {}", m.id, k));
  }
  std::sort(board.markers.begin(), board.markers.end(), [](const BoardMarker& a, const BoardMarker& b) { return a.id < b.id; });
  if (spec.layout == BoardLayout::Charuco) {
    const YAML::Node corners = root["chessboard_corners"];
    if (!corners || !corners.IsSequence() || corners.size() != board.chessboard_corners.size()) {
      throw Error(fmt::format("{} does not list the {} chessboard_corners of its layout; write it again with `ttool "
                              "board`.",
                              source, board.chessboard_corners.size()));
    }
    std::set<int> corner_ids;
    for (std::size_t i = 0; i < corners.size(); ++i) {
      const int id = field<int>(corners[i], "id", source);
      if (id < 0 || id >= static_cast<int>(board.chessboard_corners.size()) || !corner_ids.insert(id).second) {
        throw Error(fmt::format("{}: chessboard corner id {} is repeated or not on a {}x{} board; write it again with "
                                "`ttool board`.",
                                source, id, spec.rows, spec.cols));
      }
      board.chessboard_corners[static_cast<std::size_t>(id)].position_mm =
          point(corners[i]["xyz_mm"], source, fmt::format("chessboard corner {}", id));
    }
  }
  return board;
}

Board read_board_yaml(const std::filesystem::path& path) { return parse_board_yaml(read_file(path), path.string()); }

void write_board_yaml(const Board& board, const std::filesystem::path& path) {
  write_file_atomic(path, to_board_yaml(board));
}

}  // namespace ttool::scale
