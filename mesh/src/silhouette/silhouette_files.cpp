// Masks on disk: a user's own masks in, the segmenter's masks and confidences out.
#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"
#include "ttool/mesh/silhouette.hpp"

namespace ttool::mesh {

cv::Mat read_user_mask(const std::filesystem::path& file, const Camera& camera) {
  if (!std::filesystem::is_regular_file(file)) {
    throw Error(fmt::format("{}: the mask file does not exist; give one mask per image (8-bit, white = tool).", file.string()));
  }
  const cv::Mat image = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  if (image.empty()) {
    throw Error(fmt::format("{}: not a readable image; save the mask as an 8-bit PNG (white = tool).", file.string()));
  }
  if (image.depth() != CV_8U) {
    throw Error(fmt::format("{}: the mask is not 8-bit; save it as an 8-bit grey PNG (white = tool).", file.string()));
  }
  if (image.cols != camera.width() || image.rows != camera.height()) {
    throw Error(fmt::format("{}: the mask is {}x{} but its image is {}x{}; make the mask the size of the photo.",
                            file.string(), image.cols, image.rows, camera.width(), camera.height()));
  }
  cv::Mat gray;
  if (image.channels() == 1) {
    gray = image;
  } else if (image.channels() == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY);
  } else {
    throw Error(fmt::format("{}: the mask has {} channels; save it as an 8-bit grey PNG (white = tool).", file.string(),
                            image.channels()));
  }
  cv::Mat mask;
  cv::threshold(gray, mask, 127, 255, cv::THRESH_BINARY);
  return mask;
}

void write_silhouettes(const std::filesystem::path& dir, const std::vector<std::string>& names,
                       const std::vector<Silhouette>& silhouettes) {
  if (names.size() != silhouettes.size()) {
    throw Error(fmt::format("{}: {} image names for {} silhouettes; pass one name per mask.", dir.string(), names.size(),
                            silhouettes.size()));
  }
  nlohmann::json images = nlohmann::json::array();
  for (std::size_t i = 0; i < names.size(); ++i) {
    const Silhouette& s = silhouettes[i];
    if (s.mask.empty() || s.mask.type() != CV_8UC1) {
      throw Error(fmt::format("{}: the mask of {} is not an 8-bit grey image; segment the image first.", dir.string(), names[i]));
    }
    const std::string file = names[i] + ".png";
    const std::filesystem::path path = dir / file;
    std::filesystem::create_directories(path.parent_path());
    std::vector<std::uint8_t> bytes;
    cv::imencode(".png", s.mask, bytes, {cv::IMWRITE_PNG_COMPRESSION, 6});
    write_file_atomic(path, std::string(bytes.begin(), bytes.end()));
    images.push_back({{"name", names[i]},
                      {"mask", file},
                      {"confidence", std::round(s.confidence * 1e4) / 1e4},
                      {"mask_pixels", cv::countNonZero(s.mask)},
                      {"note", s.note}});
  }
  const nlohmann::json document = {{"format", "ttool-silhouettes"}, {"version", 1}, {"images", images}};
  std::filesystem::create_directories(dir);
  write_file_atomic(dir / "silhouettes.json", document.dump(2) + "\n");
}

}  // namespace ttool::mesh
