#pragma once
// Frames in and out of the tracker command: a video file or a folder of images, and the overlay
// video that shows the projected model contour and the status.
#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "ttool/track/tracker.hpp"

namespace ttool::track {

class FrameSource {
 public:
  // A folder is read as its image files (png, jpg, jpeg, bmp, ppm, tif, tiff) in name order;
  // anything else is opened as a video. Throws ttool::Error naming `path` when it cannot be read.
  explicit FrameSource(const std::filesystem::path& path);
  ~FrameSource();
  // The next frame as 8-bit BGR; false at the end.
  bool next(cv::Mat& bgr);
  // Frames per second of the video; 30 for a folder of images.
  double fps() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Draws the contour points and "STATUS score" on a copy of the frame: green TRACK, amber
// FREEZE, red RESET.
cv::Mat draw_overlay(const cv::Mat& bgr, const std::vector<Eigen::Vector2d>& contour, const FrameResult& result);

class OverlayWriter {
 public:
  // An MPEG-4 video (fourcc mp4v); throws ttool::Error naming `path` when it cannot be written.
  OverlayWriter(const std::filesystem::path& path, double fps, cv::Size size);
  ~OverlayWriter();
  void write(const cv::Mat& bgr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ttool::track
