// `ttool board`: a printable marker board (PDF, SVG, PNG at exact size) and its board.yaml, the
// layout the scale stage fits (docs/formats/board.md).
#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "ttool/core/error.hpp"
#include "ttool/scale/board.hpp"
#include "ttool/scale/board_print.hpp"

namespace ttool::cli {

void register_board(CLI::App& app) {
  CLI::App* command = app.add_subcommand("board", "Write a printable marker board and board.yaml");
  struct Options {
    std::string layout = "charuco";
    int rows = 0;
    int cols = 0;
    double square = 0.0;
    double marker = 0.0;
    std::string dict;
    std::string out;
    double measured_square = 0.0;
    double dpi = scale::PrintOptions{}.dpi;
    double margin = scale::PrintOptions{}.margin_mm;
  };
  auto o = std::make_shared<Options>();
  command->add_option("--layout", o->layout, "charuco or apriltag-grid")->capture_default_str();
  command->add_option("--rows", o->rows, "Squares (charuco) or tag cells (apriltag-grid) down the page")->required();
  command->add_option("--cols", o->cols, "Squares or tag cells across the page")->required();
  command->add_option("--square", o->square, "Side of a chessboard square or tag cell, mm")->required();
  command->add_option("--marker", o->marker, "Side of a marker's outer black border, mm")->required();
  command->add_option("--dict", o->dict, "Marker dictionary (default DICT_6X6_250 for charuco, tag36h11 for apriltag-grid)");
  command->add_option("--out", o->out, "Folder for board.pdf, board.svg, board.png and board.yaml")->required();
  auto* measured = command->add_option("--measured-square", o->measured_square,
                                       "The side of one printed square measured with a caliper, mm: board.yaml is "
                                       "scaled by measured / nominal");
  command->add_option("--dpi", o->dpi, "Resolution of board.png")->capture_default_str();
  command->add_option("--margin", o->margin, "White margin around the board, mm")->capture_default_str();
  command->footer(
      "Examples:\n"
      "  ttool board --layout charuco --rows 7 --cols 5 --square 36 --marker 27 --out board\n"
      "  ttool board --layout apriltag-grid --rows 6 --cols 4 --square 45 --marker 34 --out tags\n"
      "  ttool board --layout charuco --rows 7 --cols 5 --square 36 --marker 27 --measured-square 35.84 --out board\n"
      "Print board.pdf at 100 % (actual size, no fit to page), measure one square with a caliper, and run the\n"
      "same command again with --measured-square.");
  on_run(command, [o, measured] {
    scale::BoardSpec spec;
    spec.layout = scale::parse_board_layout(o->layout);
    spec.rows = o->rows;
    spec.cols = o->cols;
    spec.square_mm = o->square;
    spec.marker_mm = o->marker;
    spec.dictionary = o->dict;
    if (measured->count() > 0) spec.measured_square_mm = o->measured_square;
    const scale::Board board = scale::make_board(spec);
    scale::PrintOptions print;
    print.dpi = o->dpi;
    print.margin_mm = o->margin;
    const scale::BoardFiles files = scale::write_board_files(board, print, o->out);
    const scale::BoardArtwork art = scale::board_artwork(board, print.margin_mm);
    std::printf("wrote %s: %s %d x %d, %zu markers (%s), %zu chessboard corners; page %.3f x %.3f mm\n", o->out.c_str(),
                std::string(scale::to_string(spec.layout)).c_str(), spec.cols, spec.rows, board.markers.size(),
                board.spec.dictionary.c_str(), board.chessboard_corners.size(), art.page_size_mm.x(), art.page_size_mm.y());
    std::printf("  %s\n  %s\n  %s (%.0f dpi)\n  %s\n", files.pdf.c_str(), files.svg.c_str(), files.png.c_str(), print.dpi,
                files.yaml.c_str());
    if (spec.measured_square_mm) {
      std::printf("board.yaml is scaled by %.6f (measured %.4g mm / nominal %.4g mm); the printouts keep the nominal size\n",
                  board.scale_correction, *spec.measured_square_mm, spec.square_mm);
    } else {
      std::printf("print board.pdf at 100 %% (actual size), measure one square with a caliper, then run again with "
                  "--measured-square MM\n");
    }
    return 0;
  });
}

}  // namespace ttool::cli
