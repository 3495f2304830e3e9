#include <fmt/format.h>

#include "number_text.hpp"
#include "ttool/scale/board_print.hpp"

namespace ttool::scale {

namespace {

using detail::fixed_text;
constexpr int kDecimals = 6;  // 1 nm

std::string xml_escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else out += c;
  }
  return out;
}

}  // namespace

std::string to_board_svg(const BoardArtwork& art) {
  const std::string w = fixed_text(art.page_size_mm.x(), kDecimals);
  const std::string h = fixed_text(art.page_size_mm.y(), kDecimals);
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<!-- ttool board (docs/formats/board.md): 1 user unit = 1 mm; print at 100 % (actual size). -->\n";
  out += fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}mm\" height=\"{1}mm\" viewBox=\"0 0 {0} {1}\">\n",
                     w, h);
  out += fmt::format("<rect x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" fill=\"#ffffff\"/>\n", w, h);
  out += "<g fill=\"#000000\">\n";
  for (const BlackRect& r : art.black) {
    out += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/>\n", fixed_text(art.margin_mm + r.x, kDecimals),
                       fixed_text(art.margin_mm + r.y, kDecimals), fixed_text(r.width, kDecimals),
                       fixed_text(r.height, kDecimals));
  }
  out += "</g>\n";
  if (art.caption_font_mm > 0.0) {
    out += fmt::format("<text x=\"{}\" y=\"{}\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"{}\" "
                       "fill=\"#000000\">{}</text>\n",
                       fixed_text(art.caption_baseline_mm.x(), 4), fixed_text(art.caption_baseline_mm.y(), 4),
                       fixed_text(art.caption_font_mm, 4), xml_escaped(art.caption));
  }
  out += "</svg>\n";
  return out;
}

}  // namespace ttool::scale
