#include "ttool/track/frame_io.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <set>
#include <string>

#include "ttool/core/error.hpp"

namespace ttool::track {

namespace fs = std::filesystem;

struct FrameSource::Impl {
  std::vector<fs::path> images;
  std::size_t next_image = 0;
  cv::VideoCapture video;
  bool is_video = false;
};

FrameSource::FrameSource(const fs::path& path) : impl_(std::make_unique<Impl>()) {
  if (!fs::exists(path)) throw Error("--input " + path.string() + " does not exist; give a video file or a folder of frames.");
  if (fs::is_directory(path)) {
    static const std::set<std::string> extensions = {".png", ".jpg", ".jpeg", ".bmp", ".ppm", ".tif", ".tiff"};
    for (const auto& entry : fs::directory_iterator(path)) {
      std::string ext = entry.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (entry.is_regular_file() && extensions.count(ext)) impl_->images.push_back(entry.path());
    }
    std::sort(impl_->images.begin(), impl_->images.end());
    if (impl_->images.empty()) throw Error("--input folder " + path.string() + " holds no png/jpg/bmp/ppm/tif frames; put the frames there.");
    return;
  }
  impl_->is_video = true;
  if (!impl_->video.open(path.string()))
    throw Error("--input " + path.string() + " cannot be opened as a video; give an mp4/avi file or a folder of frames.");
}

FrameSource::~FrameSource() = default;

bool FrameSource::next(cv::Mat& bgr) {
  if (impl_->is_video) return impl_->video.read(bgr) && !bgr.empty();
  if (impl_->next_image >= impl_->images.size()) return false;
  const fs::path& file = impl_->images[impl_->next_image++];
  bgr = cv::imread(file.string(), cv::IMREAD_COLOR);
  if (bgr.empty()) throw Error("Frame " + file.string() + " cannot be read as an image; replace or remove it.");
  return true;
}

double FrameSource::fps() const {
  if (!impl_->is_video) return 30.0;
  const double fps = impl_->video.get(cv::CAP_PROP_FPS);
  return fps > 0.0 && fps < 1000.0 ? fps : 30.0;
}

cv::Mat draw_overlay(const cv::Mat& bgr, const std::vector<Eigen::Vector2d>& contour, const FrameResult& result) {
  cv::Mat out = bgr.clone();
  const cv::Scalar colour = result.status == TrackStatus::track    ? cv::Scalar(60, 220, 60)
                            : result.status == TrackStatus::freeze ? cv::Scalar(0, 190, 255)
                                                                   : cv::Scalar(40, 40, 230);
  for (const Eigen::Vector2d& p : contour) {
    cv::circle(out, cv::Point(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y()))), 2, colour, cv::FILLED,
               cv::LINE_AA);
  }
  char text[64];
  std::snprintf(text, sizeof text, "%s%s %.3f", std::string(to_string(result.status)).c_str(), result.paused ? " (paused)" : "",
                result.score);
  cv::putText(out, text, cv::Point(20, 40), cv::FONT_HERSHEY_SIMPLEX, 1.0, cv::Scalar(0, 0, 0), 4, cv::LINE_AA);
  cv::putText(out, text, cv::Point(20, 40), cv::FONT_HERSHEY_SIMPLEX, 1.0, colour, 2, cv::LINE_AA);
  return out;
}

struct OverlayWriter::Impl {
  cv::VideoWriter writer;
};

OverlayWriter::OverlayWriter(const fs::path& path, double fps, cv::Size size) : impl_(std::make_unique<Impl>()) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  if (!impl_->writer.open(path.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps, size))
    throw Error("--overlay " + path.string() + " cannot be written as an MPEG-4 video; give a writable .mp4 path.");
}

OverlayWriter::~OverlayWriter() = default;

void OverlayWriter::write(const cv::Mat& bgr) { impl_->writer.write(bgr); }

}  // namespace ttool::track
