#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "ttool/core/error.hpp"
#include "ttool/scale/board_print.hpp"

namespace ttool::scale {

namespace {

constexpr double kMmPerInch = 25.4;
constexpr double kMaxPixels = 400e6;

// Adds the exact area coverage of [x0, x1] x [y0, y1] (pixel-edge units) to `darkness`.
void add_coverage(cv::Mat& darkness, double x0, double y0, double x1, double y1) {
  const int i0 = std::max(0, static_cast<int>(std::floor(x0)));
  const int i1 = std::min(darkness.cols, static_cast<int>(std::ceil(x1)));
  const int j0 = std::max(0, static_cast<int>(std::floor(y0)));
  const int j1 = std::min(darkness.rows, static_cast<int>(std::ceil(y1)));
  for (int j = j0; j < j1; ++j) {
    const double cover_y = std::min<double>(j + 1, y1) - std::max<double>(j, y0);
    auto* row = darkness.ptr<float>(j);
    for (int i = i0; i < i1; ++i) row[i] += static_cast<float>(cover_y * (std::min<double>(i + 1, x1) - std::max<double>(i, x0)));
  }
}

}  // namespace

Eigen::Vector2d BoardRaster::pixel_of(const Eigen::Vector3d& board_mm) const {
  const double px_per_mm = dpi / kMmPerInch;
  return Eigen::Vector2d(origin_px + board_mm.x() * px_per_mm - 0.5, origin_px + board_mm.y() * px_per_mm - 0.5);
}

BoardRaster render_board_raster(const Board& board, const PrintOptions& options) {
  if (!std::isfinite(options.dpi) || options.dpi < 50.0 || options.dpi > 4800.0) {
    throw Error(fmt::format("--dpi {} is outside 50 to 4800; give the printer's resolution, e.g. 600.", options.dpi));
  }
  const BoardArtwork art = board_artwork(board, options.margin_mm);
  const double px_per_mm = options.dpi / kMmPerInch;
  BoardRaster raster;
  raster.dpi = options.dpi;
  // The board starts on a pixel edge, so a print at `dpi` puts every module at its true size.
  raster.origin_px = static_cast<int>(std::ceil(options.margin_mm * px_per_mm - 1e-9));
  const double width = 2.0 * raster.origin_px + std::ceil(art.board_size_mm.x() * px_per_mm - 1e-9);
  const double height = 2.0 * raster.origin_px + std::ceil(art.board_size_mm.y() * px_per_mm - 1e-9);
  if (width * height > kMaxPixels) {
    throw Error(fmt::format("the board PNG would be {:.0f} x {:.0f} pixels; lower --dpi (the SVG and PDF are exact at "
                            "any size).",
                            width, height));
  }
  cv::Mat darkness(static_cast<int>(height), static_cast<int>(width), CV_32F, cv::Scalar(0.0));
  for (const BlackRect& r : art.black) {
    add_coverage(darkness, raster.origin_px + r.x * px_per_mm, raster.origin_px + r.y * px_per_mm,
                 raster.origin_px + (r.x + r.width) * px_per_mm, raster.origin_px + (r.y + r.height) * px_per_mm);
  }
  raster.image.create(darkness.size(), CV_8UC1);
  for (int j = 0; j < darkness.rows; ++j) {
    const auto* in = darkness.ptr<float>(j);
    auto* out = raster.image.ptr<unsigned char>(j);
    for (int i = 0; i < darkness.cols; ++i) {
      out[i] = static_cast<unsigned char>(std::lround(255.0 * (1.0 - std::clamp(static_cast<double>(in[i]), 0.0, 1.0))));
    }
  }
  return raster;
}

std::string encode_board_png(const BoardRaster& raster) {
  auto out = OIIO::ImageOutput::create("png");
  if (!out) throw Error("OpenImageIO cannot write PNG (" + OIIO::geterror() + "); install OpenImageIO with PNG support.");
  OIIO::ImageSpec spec(raster.image.cols, raster.image.rows, 1, OIIO::TypeDesc::UINT8);
  spec.attribute("XResolution", static_cast<float>(raster.dpi));
  spec.attribute("YResolution", static_cast<float>(raster.dpi));
  spec.attribute("ResolutionUnit", "inch");
  OIIO::Filesystem::IOVecOutput memory;
  out->set_ioproxy(&memory);
  const cv::Mat pixels = raster.image.isContinuous() ? raster.image : raster.image.clone();
  if (!out->open("board.png", spec) || !out->write_image(OIIO::TypeDesc::UINT8, pixels.data) || !out->close()) {
    throw Error("cannot encode the board PNG (" + out->geterror() + "); lower --dpi or report the failure.");
  }
  const auto& bytes = memory.buffer();
  return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

}  // namespace ttool::scale
