#include "render_capture_files.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <set>
#include <string>

#include "ttool/core/atomic_file.hpp"
#include "ttool/core/colmap_model.hpp"
#include "ttool/scale/board_print.hpp"
#include "ttool/scale/board_yaml.hpp"

namespace ttool::cli {

render::BoardTexture prepare_capture_board(const render::Recipe& recipe, const std::filesystem::path& out_dir) {
  const scale::Board board = scale::read_board_yaml(recipe.capture.board_yaml);
  scale::PrintOptions print;
  // Fine enough for a camera half a metre away (about 0.1 mm per texel), small enough to keep
  // the texture in memory as float RGB.
  const double page_long_mm = std::max(board.size_mm.x(), board.size_mm.y()) + 2.0 * print.margin_mm;
  print.dpi = std::min(600.0, 2048.0 * 25.4 / page_long_mm);
  const scale::BoardRaster raster = scale::render_board_raster(board, print);
  const std::filesystem::path image = out_dir / "capture" / "board_texture.png";
  std::filesystem::create_directories(image.parent_path());
  write_file_atomic(image, scale::encode_board_png(raster));

  render::BoardTexture texture;
  texture.image = image;
  const double mm_per_px = 25.4 / raster.dpi;
  texture.page_size_mm = Eigen::Vector2d(raster.image.cols, raster.image.rows) * mm_per_px;
  texture.page_origin_mm = -Eigen::Vector2d::Constant(raster.origin_px * mm_per_px);
  texture.board_size_mm = board.size_mm;
  return texture;
}

void write_capture_photo(const render::Recipe& recipe, const render::DatasetFrame& frame,
                         const std::filesystem::path& out_dir) {
  const std::filesystem::path path =
      render::capture_scene_dir(out_dir, frame.scene_id) / "images" / render::capture_image_name(frame.image_id);
  std::filesystem::create_directories(path.parent_path());
  const cv::Mat rgb(frame.camera.height(), frame.camera.width(), CV_8UC3, const_cast<std::uint8_t*>(frame.rgb8.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<std::uint8_t> bytes;
  cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, recipe.output.jpeg_quality});
  write_file_atomic(path, std::string(bytes.begin(), bytes.end()));
}

void write_capture_ground_truth(const render::Recipe& recipe, const render::RecipeInputs& inputs,
                                const std::vector<int>& indices, const std::filesystem::path& out_dir) {
  std::set<int> scenes;
  for (const int index : indices) scenes.insert(render::frame_slot(recipe, index).scene_id);
  const std::string board_text = read_file(recipe.capture.board_yaml);
  for (const int scene : scenes) {
    const std::filesystem::path dir = render::capture_scene_dir(out_dir, scene);
    std::filesystem::create_directories(dir / "sparse_gt");
    // Every view of the scene, whichever shard renders it: all shards write the same bytes.
    write_sparse_model_text(render::capture_ground_truth(recipe, inputs, scene, recipe.count), dir / "sparse_gt");
    write_file_atomic(dir / "board.yaml", board_text);
  }
}

}  // namespace ttool::cli
