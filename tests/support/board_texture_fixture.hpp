#pragma once
// A stand-in for the printed board in tests of the render and scan modules, which cannot link
// scale/ (where the real print is rasterised): `page` written as the page image of a 200 × 275 mm
// sheet holding a 175 × 250 mm board, its top-left corner 12.5 mm inside the sheet's.
#include <filesystem>

#include "ttool/render/image_output.hpp"
#include "ttool/render/recipe_frame.hpp"

namespace ttool::test {

inline render::BoardTexture board_texture(const render::RenderOutput& page, const std::filesystem::path& dir) {
  render::write_rgb_image(dir / "board.png", page, render::ToneMapping{0.0f, render::ToneCurve::clip});
  render::BoardTexture board;
  board.image = dir / "board.png";
  board.page_size_mm = Eigen::Vector2d(200.0, 275.0);
  board.page_origin_mm = Eigen::Vector2d(-12.5, -12.5);
  board.board_size_mm = Eigen::Vector2d(175.0, 250.0);
  return board;
}

// A page of one grey level.
inline render::BoardTexture plain_board_texture(const std::filesystem::path& dir, int width = 8, int height = 11,
                                                float grey = 0.8f) {
  render::RenderOutput page;
  page.width = width;
  page.height = height;
  page.rgb.assign(static_cast<std::size_t>(width) * height * 3, grey);
  return board_texture(page, dir);
}

}  // namespace ttool::test
