#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "ttool/core/error.hpp"
#include "ttool/scan/scan_report.hpp"

namespace ttool::scan::report {

namespace {

constexpr double kWidth = 640.0;
constexpr double kHeight = 300.0;
constexpr double kLeft = 52.0, kRight = 20.0, kTop = 34.0, kBottom = 46.0;

// The smallest of 1, 2, 2.5, 5 times a power of ten that is at least `raw`.
double round_up_step(double raw) {
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * decade >= raw * (1.0 - 1e-12)) return m * decade;
  }
  return 10.0 * decade;
}

}  // namespace

Histogram residual_histogram(const std::vector<double>& residuals_mm) {
  Histogram h;
  if (residuals_mm.empty()) return h;
  for (std::size_t i = 0; i < residuals_mm.size(); ++i) {
    if (!std::isfinite(residuals_mm[i])) {
      throw Error(fmt::format("report: scale residual {} of {} is not finite; pass the residuals of the board corners "
                              "used in the scale fit, in mm.",
                              i + 1, residuals_mm.size()));
    }
  }
  const auto [lo_it, hi_it] = std::minmax_element(residuals_mm.begin(), residuals_mm.end());
  const double lo = std::min(0.0, *lo_it);
  const double hi = *hi_it;
  // About sqrt(n) bins, between 5 and 30, of a width a reader can add up in their head.
  const int target_bins = std::clamp(static_cast<int>(std::ceil(std::sqrt(residuals_mm.size()))), 5, 30);
  const double span = std::max(hi - lo, 1e-6);
  h.bin_width = round_up_step(span / target_bins);
  h.first_edge = std::floor(lo / h.bin_width) * h.bin_width;
  const int bins = static_cast<int>(std::floor((hi - h.first_edge) / h.bin_width)) + 1;
  h.counts.assign(static_cast<std::size_t>(bins), 0);
  for (double r : residuals_mm) {
    const int i = std::clamp(static_cast<int>(std::floor((r - h.first_edge) / h.bin_width)), 0, bins - 1);
    ++h.counts[static_cast<std::size_t>(i)];
  }
  return h;
}

std::string residual_histogram_svg(const std::vector<double>& residuals_mm, double rms_mm) {
  const Histogram h = residual_histogram(residuals_mm);
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"{1:.0f}\" viewBox=\"0 0 {0:.0f} {1:.0f}\" "
      "font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      kWidth, kHeight);
  svg += fmt::format("<text x=\"{:.0f}\" y=\"20\" font-size=\"14\" font-weight=\"bold\">Scale residuals of the board "
                     "corners (n = {})</text>\n",
                     kLeft, residuals_mm.size());
  if (h.counts.empty()) {
    svg += fmt::format("<text x=\"{:.0f}\" y=\"{:.0f}\" font-size=\"13\">No residuals: the scan has no board scale."
                       "</text>\n</svg>\n",
                       kLeft, 0.5 * kHeight);
    return svg;
  }
  const int peak = *std::max_element(h.counts.begin(), h.counts.end());
  const int count_step = std::max(1, static_cast<int>(round_up_step(std::max(1.0, peak / 5.0))));
  const int top_count = ((peak + count_step - 1) / count_step) * count_step;
  const double plot_w = kWidth - kLeft - kRight, plot_h = kHeight - kTop - kBottom;
  const double x_lo = h.first_edge, x_hi = h.first_edge + h.bin_width * static_cast<double>(h.counts.size());
  const double x_hi_shown = std::max(x_hi, rms_mm);
  auto sx = [&](double mm) { return kLeft + (mm - x_lo) / (x_hi_shown - x_lo) * plot_w; };
  auto sy = [&](double count) { return kTop + plot_h - count / top_count * plot_h; };

  for (int c = 0; c <= top_count; c += count_step) {
    svg += fmt::format("<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"#e4e4e4\"/>\n", kLeft,
                       sy(c), kLeft + plot_w, sy(c));
    svg += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\" font-size=\"11\" text-anchor=\"end\">{}</text>\n", kLeft - 6.0,
                       sy(c) + 4.0, c);
  }
  for (std::size_t i = 0; i < h.counts.size(); ++i) {
    const double a = h.first_edge + h.bin_width * static_cast<double>(i);
    svg += fmt::format(
        "<rect class=\"bin\" data-count=\"{}\" x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\" "
        "fill=\"#4a78c0\" stroke=\"white\"/>\n",
        h.counts[i], sx(a), sy(h.counts[i]), sx(a + h.bin_width) - sx(a), sy(0) - sy(h.counts[i]));
  }
  // Edge labels, thinned so they do not overlap.
  const std::size_t label_every = std::max<std::size_t>(1, (h.counts.size() + 1 + 9) / 10);
  for (std::size_t i = 0; i <= h.counts.size(); i += label_every) {
    const double e = h.first_edge + h.bin_width * static_cast<double>(i);
    svg += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\" font-size=\"11\" text-anchor=\"middle\">{:g}</text>\n", sx(e),
                       sy(0) + 15.0, std::round(e * 1e6) / 1e6);
  }
  svg += fmt::format("<line x1=\"{0:.2f}\" y1=\"{1:.2f}\" x2=\"{2:.2f}\" y2=\"{1:.2f}\" stroke=\"#222\"/>\n", kLeft,
                     sy(0), kLeft + plot_w);
  svg += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\" font-size=\"12\" text-anchor=\"middle\">residual (mm)</text>\n",
                     kLeft + 0.5 * plot_w, kHeight - 8.0);
  svg += fmt::format("<text x=\"14\" y=\"{:.2f}\" font-size=\"12\" transform=\"rotate(-90 14 {:.2f})\" "
                     "text-anchor=\"middle\">corners</text>\n",
                     kTop + 0.5 * plot_h, kTop + 0.5 * plot_h);
  if (rms_mm > 0.0) {
    svg += fmt::format("<line class=\"rms\" x1=\"{0:.2f}\" y1=\"{1:.2f}\" x2=\"{0:.2f}\" y2=\"{2:.2f}\" "
                       "stroke=\"#c03030\" stroke-width=\"1.5\" stroke-dasharray=\"5,3\"/>\n",
                       sx(rms_mm), kTop, sy(0));
    svg += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\" font-size=\"11\" fill=\"#c03030\">RMS {:.3f} mm</text>\n",
                       sx(rms_mm) + 4.0, kTop + 10.0, rms_mm);
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace ttool::scan::report
