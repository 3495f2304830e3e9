#pragma once
#include <opencv2/aruco.hpp>
#include <cstdint>
#include <string>
#include <string_view>

namespace ttool::scale::detail {

// OpenCV's predefined ArUco dictionary of that name (DICT_6X6_250, ...); nullptr when unknown.
cv::Ptr<cv::aruco::Dictionary> aruco_dictionary(std::string_view name);

// AprilTag's tag36h11 family, created once and shared read-only (the detector only reads it).
struct apriltag_family_view {
  int ncodes;
  int nbits;
  int width_at_border;
  const uint64_t* codes;
  const uint32_t* bit_x;
  const uint32_t* bit_y;
};
apriltag_family_view tag36h11_view();

// "DICT_4X4_50, ..., tag36h11"
std::string known_names();

}  // namespace ttool::scale::detail
