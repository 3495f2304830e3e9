#include <fmt/format.h>

#include <vector>

#include "number_text.hpp"
#include "ttool/scale/board_print.hpp"

namespace ttool::scale {

namespace {

using detail::fixed_text;
constexpr double kPointsPerMm = 72.0 / 25.4;

std::string pdf_string(const std::string& text) {
  std::string out = "(";
  for (char c : text) {
    if (c == '(' || c == ')' || c == '\\') out += '\\';
    out += c;
  }
  return out + ")";
}

// The page content: a y-down millimetre frame (cm) so the rectangles are written in board mm.
std::string content_stream(const BoardArtwork& art) {
  const double page_height_pt = art.page_size_mm.y() * kPointsPerMm;
  std::string s = fmt::format("q\n{} 0 0 {} 0 {} cm\n0 g\n", fixed_text(kPointsPerMm, 12), fixed_text(-kPointsPerMm, 12),
                              fixed_text(page_height_pt, 6));
  for (const BlackRect& r : art.black) {
    s += fmt::format("{} {} {} {} re\n", fixed_text(art.margin_mm + r.x, 6), fixed_text(art.margin_mm + r.y, 6),
                     fixed_text(r.width, 6), fixed_text(r.height, 6));
  }
  s += "f\nQ\n";
  if (art.caption_font_mm > 0.0) {
    s += fmt::format("BT\n/F1 {} Tf\n{} {} Td\n{} Tj\nET\n", fixed_text(art.caption_font_mm * kPointsPerMm, 4),
                     fixed_text(art.caption_baseline_mm.x() * kPointsPerMm, 4),
                     fixed_text(page_height_pt - art.caption_baseline_mm.y() * kPointsPerMm, 4),
                     pdf_string(art.caption));
  }
  return s;
}

}  // namespace

std::string to_board_pdf(const BoardArtwork& art) {
  const std::string content = content_stream(art);
  const std::vector<std::string> objects = {
      "<< /Type /Catalog /Pages 2 0 R >>",
      "<< /Type /Pages /Kids [3 0 R] /Count 1 >>",
      fmt::format("<< /Type /Page /Parent 2 0 R /MediaBox [0 0 {} {}] /Resources << /Font << /F1 5 0 R >> >> "
                  "/Contents 4 0 R >>",
                  fixed_text(art.page_size_mm.x() * kPointsPerMm, 6), fixed_text(art.page_size_mm.y() * kPointsPerMm, 6)),
      fmt::format("<< /Length {} >>\nstream\n{}endstream", content.size(), content),
      "<< /Type /Font /Subtype /Type1 /BaseFont /Helvetica /Encoding /WinAnsiEncoding >>",
  };
  std::string pdf = "%PDF-1.4\n%\xE2\xE3\xCF\xD3\n";
  std::vector<std::size_t> offsets;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    offsets.push_back(pdf.size());
    pdf += fmt::format("{} 0 obj\n{}\nendobj\n", i + 1, objects[i]);
  }
  const std::size_t xref = pdf.size();
  pdf += fmt::format("xref\n0 {}\n0000000000 65535 f \n", objects.size() + 1);
  for (std::size_t offset : offsets) pdf += fmt::format("{:010d} 00000 n \n", offset);
  pdf += fmt::format("trailer\n<< /Size {} /Root 1 0 R >>\nstartxref\n{}\n%%EOF\n", objects.size() + 1, xref);
  return pdf;
}

}  // namespace ttool::scale
