#pragma once
#include <fmt/format.h>

#include <cmath>
#include <string>

namespace ttool::scale::detail {

// The shortest text that reads back as `value` rounded to 10^-decimals: stable, short numbers in
// files (49.75, not 49.750000000000007).
inline std::string number_text(double value, int decimals) {
  const double unit = std::pow(10.0, decimals);
  double rounded = std::round(value * unit) / unit;
  if (rounded == 0.0) rounded = 0.0;  // no "-0"
  return fmt::format("{}", rounded);
}

}  // namespace ttool::scale::detail

namespace ttool::scale::detail {

// Fixed-point text with at most `decimals` decimals and no exponent (PDF has no exponent
// notation): 12.5, 0.0254, 210.
inline std::string fixed_text(double value, int decimals) {
  std::string text = fmt::format("{:.{}f}", value, decimals);
  if (text.find('.') != std::string::npos) {
    while (text.back() == '0') text.pop_back();
    if (text.back() == '.') text.pop_back();
  }
  if (text == "-0") text = "0";
  return text;
}

}  // namespace ttool::scale::detail
