// Camera-side augmentation of the tone-mapped image: what the onboard camera's ISP and the
// wireless link do to a frame (colour shifts, defocus, noise, compression).
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "recipe_internal.hpp"

namespace ttool::render::recipe_detail {

std::vector<std::uint8_t> post_augment(const std::vector<std::uint8_t>& rgb8, int width, int height,
                                       const PostAugmentation& a, RecipeRandom& rng) {
  const double hue = rng.uniform(-a.hue_shift_deg, a.hue_shift_deg);
  const double brightness = rng.uniform(a.brightness);
  const double temperature = rng.uniform(-a.temperature_shift, a.temperature_shift);
  const bool blur = rng.chance(a.blur_probability);
  const double blur_sigma = rng.uniform(a.blur_sigma_px);
  const double noise_sigma = rng.uniform(a.noise_sigma);
  const bool jpeg = rng.chance(a.jpeg_probability);
  const int quality = static_cast<int>(std::lround(rng.uniform(a.jpeg_quality)));

  cv::Mat bytes(height, width, CV_8UC3, const_cast<std::uint8_t*>(rgb8.data()));
  cv::Mat image;
  bytes.convertTo(image, CV_32FC3, 1.0 / 255.0);
  if (hue != 0.0) {
    cv::Mat hsv;
    cv::cvtColor(image, hsv, cv::COLOR_RGB2HSV);  // float: H in degrees
    for (int y = 0; y < height; ++y) {
      auto* row = hsv.ptr<cv::Vec3f>(y);
      for (int x = 0; x < width; ++x) row[x][0] = static_cast<float>(std::fmod(row[x][0] + hue + 360.0, 360.0));
    }
    cv::cvtColor(hsv, image, cv::COLOR_HSV2RGB);
  }
  const cv::Scalar gain(brightness * (1.0 + temperature), brightness, brightness * (1.0 - temperature));
  cv::multiply(image, gain, image);
  if (blur && blur_sigma > 0.0) cv::GaussianBlur(image, image, cv::Size(0, 0), blur_sigma, blur_sigma, cv::BORDER_REFLECT);
  // Shot noise grows with the square root of the signal; read noise is the floor.
  if (noise_sigma > 0.0) {
    for (int y = 0; y < height; ++y) {
      auto* row = image.ptr<cv::Vec3f>(y);
      for (int x = 0; x < width; ++x) {
        for (int c = 0; c < 3; ++c) {
          const double level = std::max(0.0, static_cast<double>(row[x][c]));
          const double sigma = noise_sigma / 255.0 * std::sqrt(0.2 + 1.6 * level);
          row[x][c] = static_cast<float>(row[x][c] + sigma * rng.normal());
        }
      }
    }
  }
  cv::Mat out;
  image.convertTo(out, CV_8UC3, 255.0);
  if (jpeg) {
    std::vector<std::uint8_t> encoded;
    cv::Mat bgr;
    cv::cvtColor(out, bgr, cv::COLOR_RGB2BGR);
    cv::imencode(".jpg", bgr, encoded, {cv::IMWRITE_JPEG_QUALITY, quality});
    cv::cvtColor(cv::imdecode(encoded, cv::IMREAD_COLOR), out, cv::COLOR_BGR2RGB);
  }
  return std::vector<std::uint8_t>(out.datastart, out.dataend);
}

}  // namespace ttool::render::recipe_detail
