// The printed outputs have the exact physical size: the numbers are parsed back from the files.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <sstream>
#include <string>

#include "board_fixtures.hpp"
#include "test_data.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"
#include "ttool/scale/board_print.hpp"

namespace {

using namespace ttool::scale;
using ttool::scale::test::spec_of;

constexpr double kPointsPerMm = 72.0 / 25.4;

std::string fmt_mm(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// The numbers written right after the first occurrence of `prefix` (std::regex is avoided: GCC
// 12 warns inside <regex> under the sanitizers).
std::vector<double> numbers_after(const std::string& text, const std::string& prefix, int count,
                                  std::size_t from = 0) {
  const std::size_t at = text.find(prefix, from);
  EXPECT_NE(at, std::string::npos) << prefix;
  std::vector<double> out;
  if (at == std::string::npos) return out;
  std::istringstream in(text.substr(at + prefix.size(), 200));
  for (int i = 0; i < count; ++i) {
    double v = 0.0;
    in >> v;
    out.push_back(v);
    while (in && (in.peek() == '"' || in.peek() == ' ')) in.get();
  }
  return out;
}

double number_after(const std::string& text, const std::string& prefix) {
  const auto v = numbers_after(text, prefix, 1);
  return v.empty() ? 0.0 : v[0];
}

TEST(BoardPrint, SvgIsInMillimetresAtTheExactPageSize) {
  const Board board = make_board(spec_of(BoardLayout::Charuco, 7, 5, 36.3, 27.1));
  const BoardArtwork art = board_artwork(board, 12.5);
  const std::string svg = to_board_svg(art);
  const double w = 5 * 36.3 + 25, h = 7 * 36.3 + 25;
  EXPECT_NEAR(number_after(svg, "width=\""), w, 1e-6);
  EXPECT_NE(svg.find(fmt_mm(w) + "mm\" height=\"" + fmt_mm(h) + "mm\""), std::string::npos) << "mm units";
  EXPECT_NEAR(number_after(svg, "height=\""), h, 1e-6);
  const auto box = numbers_after(svg, "viewBox=\"0 0 ", 2);
  ASSERT_EQ(box.size(), 2u);
  EXPECT_NEAR(box[0], w, 1e-6);
  EXPECT_NEAR(box[1], h, 1e-6);
  // The top-left chessboard square is black, one square in size, at the margin.
  EXPECT_NE(svg.find("<rect x=\"12.5\" y=\"12.5\" width=\"36.3\" height=\"36.3\"/>"), std::string::npos);
  // Black area in the file equals the artwork's: every module is there.
  double area_file = 0.0, area_art = 0.0;
  for (std::size_t at = svg.find("<g fill"); (at = svg.find("<rect x=\"", at + 1)) != std::string::npos;) {
    const double width = numbers_after(svg, "width=\"", 1, at)[0];
    const double height = numbers_after(svg, "height=\"", 1, at)[0];
    area_file += width * height;
  }
  for (const BlackRect& r : art.black) area_art += r.width * r.height;
  EXPECT_NEAR(area_file, area_art, 1e-3);
  EXPECT_GT(area_art, 17 * 36.3 * 36.3);  // the black squares alone
}

TEST(BoardPrint, PdfPageIsTheBoardPlusMarginInPoints) {
  const Board board = make_board(spec_of(BoardLayout::AprilTagGrid, 4, 3, 50, 38));
  const BoardArtwork art = board_artwork(board, 10);
  const std::string pdf = to_board_pdf(art);
  ASSERT_EQ(pdf.rfind("%PDF-1.4\n", 0), 0u);
  const auto media = numbers_after(pdf, "/MediaBox [0 0 ", 2);
  ASSERT_EQ(media.size(), 2u);
  EXPECT_NEAR(media[0], (3 * 50 + 20) * kPointsPerMm, 1e-5);
  EXPECT_NEAR(media[1], (4 * 50 + 20) * kPointsPerMm, 1e-5);
  // The content draws in mm through one y-down scale matrix.
  EXPECT_NE(pdf.find("2.834645669291 0 0 -2.834645669291 0 623.622047 cm"), std::string::npos);
  // Every xref offset points at its object and startxref at the table: a reader can open it.
  const std::size_t xref = pdf.find("\nxref\n") + 1;
  EXPECT_EQ(static_cast<std::size_t>(number_after(pdf, "startxref\n")), xref);
  int object = 1;
  for (std::size_t at = pdf.find(" 00000 n ", xref); at != std::string::npos; at = pdf.find(" 00000 n ", at + 1), ++object) {
    const auto offset = static_cast<std::size_t>(std::stoull(pdf.substr(at - 10, 10)));
    EXPECT_EQ(pdf.compare(offset, std::to_string(object).size() + 6, std::to_string(object) + " 0 obj"), 0) << object;
  }
  EXPECT_EQ(object, 6);
  // The stream length is the byte count between stream and endstream.
  const std::size_t start = pdf.find("stream\n") + 7;
  const std::size_t end = pdf.find("endstream");
  EXPECT_EQ(static_cast<std::size_t>(number_after(pdf, "/Length ")), end - start);
  // 12 tags of 8x8 cells: at least the 4 border runs per tag, each a filled rectangle.
  std::size_t rects = 0;
  for (std::size_t p = pdf.find(" re\n"); p != std::string::npos; p = pdf.find(" re\n", p + 1)) ++rects;
  EXPECT_EQ(rects, art.black.size());
  EXPECT_GT(rects, 12u * 8u * 2u);
}

// The PNG's pHYs chunk: pixels per metre on both axes, unit 1 (metre).
std::optional<std::array<std::uint32_t, 2>> png_pixels_per_metre(const std::string& png) {
  const std::size_t at = png.find("pHYs");
  if (at == std::string::npos || at + 13 > png.size()) return std::nullopt;
  auto be32 = [&](std::size_t p) {
    return (std::uint32_t(std::uint8_t(png[p])) << 24) | (std::uint32_t(std::uint8_t(png[p + 1])) << 16) |
           (std::uint32_t(std::uint8_t(png[p + 2])) << 8) | std::uint32_t(std::uint8_t(png[p + 3]));
  };
  if (png[at + 12] != 1) return std::nullopt;
  return std::array<std::uint32_t, 2>{be32(at + 4), be32(at + 8)};
}

TEST(BoardPrint, PngCarriesItsDpiAndExactPixelPitch) {
  const Board board = make_board(spec_of(BoardLayout::Charuco, 5, 4, 25.4, 19.05));
  PrintOptions options;
  options.dpi = 300;
  options.margin_mm = 12.7;
  const BoardRaster raster = render_board_raster(board, options);
  // 25.4 mm squares are 300 px; 12.7 mm margins 150 px.
  EXPECT_EQ(raster.origin_px, 150);
  EXPECT_EQ(raster.image.cols, 4 * 300 + 300);
  EXPECT_EQ(raster.image.rows, 5 * 300 + 300);
  EXPECT_EQ(raster.image.at<unsigned char>(150, 150), 0);       // first square black
  EXPECT_EQ(raster.image.at<unsigned char>(149, 149), 255);     // margin white
  EXPECT_EQ(raster.image.at<unsigned char>(150, 450), 255);     // second square white around its marker
  const std::string png = encode_board_png(raster);
  ASSERT_EQ(png.compare(1, 3, "PNG"), 0);
  const auto ppm = png_pixels_per_metre(png);
  ASSERT_TRUE(ppm);
  EXPECT_NEAR((*ppm)[0] * 0.0254, 300.0, 0.02);
  EXPECT_NEAR((*ppm)[1] * 0.0254, 300.0, 0.02);
  EXPECT_EQ(encode_board_png(render_board_raster(board, options)), png) << "same board, same bytes";
}

TEST(BoardPrint, EdgesInsidePixelsAreDrawnWithTheirArea) {
  // At 254 dpi (10 px a mm) a 10.05 mm square is 100.5 px: its right edge halves a pixel.
  const Board board = make_board(spec_of(BoardLayout::Charuco, 3, 3, 10.05, 6));
  PrintOptions options;
  options.dpi = 254;
  options.margin_mm = 1;
  const BoardRaster raster = render_board_raster(board, options);
  // The first square spans 100.5 px from the origin: the pixel 100 px in is half covered.
  const int edge = raster.origin_px + 100;
  EXPECT_NEAR(raster.image.at<unsigned char>(raster.origin_px + 10, edge), 128, 1);
  EXPECT_EQ(raster.image.at<unsigned char>(raster.origin_px + 10, edge - 1), 0);
}

TEST(BoardPrint, AllFilesWrittenTogether) {
  const auto dir = ttool::test::scratch_dir("board_files");
  const Board board = make_board(spec_of(BoardLayout::AprilTagGrid, 2, 2, 30, 20));
  PrintOptions options;
  options.dpi = 150;
  const BoardFiles files = write_board_files(board, options, dir / "out");
  for (const auto& p : {files.yaml, files.png, files.svg, files.pdf}) {
    EXPECT_TRUE(std::filesystem::exists(p)) << p;
    EXPECT_GT(std::filesystem::file_size(p), 100u) << p;
  }
  options.dpi = 10;
  EXPECT_THROW(write_board_files(board, options, dir / "bad"), ttool::Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad")) << "nothing written for a bad option";
}

}  // namespace
