#include <fmt/format.h>

#include <system_error>

#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"
#include "ttool/scale/board_print.hpp"
#include "ttool/scale/board_yaml.hpp"

namespace ttool::scale {

BoardFiles write_board_files(const Board& board, const PrintOptions& options, const std::filesystem::path& dir) {
  // Everything is built before anything is written, so a bad option leaves nothing behind.
  const BoardArtwork art = board_artwork(board, options.margin_mm);
  const std::string png = encode_board_png(render_board_raster(board, options));
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(fmt::format("cannot create --out {} ({}); choose a folder you can write.", dir.string(), ec.message()));
  BoardFiles files{dir / "board.yaml", dir / "board.png", dir / "board.svg", dir / "board.pdf"};
  write_file_atomic(files.png, png);
  write_file_atomic(files.svg, to_board_svg(art));
  write_file_atomic(files.pdf, to_board_pdf(art));
  write_board_yaml(board, files.yaml);
  return files;
}

}  // namespace ttool::scale
