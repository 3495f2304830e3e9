#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <fmt/format.h>

#include <array>
#include <memory>
#include <utility>

#include "aruco_dictionary.hpp"
#include "ttool/core/error.hpp"
#include "ttool/scale/marker_codes.hpp"

namespace ttool::scale {

namespace detail {

namespace {
constexpr std::array<std::pair<std::string_view, int>, 17> kArucoNames{{
    {"DICT_4X4_50", cv::aruco::DICT_4X4_50},       {"DICT_4X4_100", cv::aruco::DICT_4X4_100},
    {"DICT_4X4_250", cv::aruco::DICT_4X4_250},     {"DICT_4X4_1000", cv::aruco::DICT_4X4_1000},
    {"DICT_5X5_50", cv::aruco::DICT_5X5_50},       {"DICT_5X5_100", cv::aruco::DICT_5X5_100},
    {"DICT_5X5_250", cv::aruco::DICT_5X5_250},     {"DICT_5X5_1000", cv::aruco::DICT_5X5_1000},
    {"DICT_6X6_50", cv::aruco::DICT_6X6_50},       {"DICT_6X6_100", cv::aruco::DICT_6X6_100},
    {"DICT_6X6_250", cv::aruco::DICT_6X6_250},     {"DICT_6X6_1000", cv::aruco::DICT_6X6_1000},
    {"DICT_7X7_50", cv::aruco::DICT_7X7_50},       {"DICT_7X7_100", cv::aruco::DICT_7X7_100},
    {"DICT_7X7_250", cv::aruco::DICT_7X7_250},     {"DICT_7X7_1000", cv::aruco::DICT_7X7_1000},
    {"DICT_ARUCO_ORIGINAL", cv::aruco::DICT_ARUCO_ORIGINAL},
}};

struct FamilyDeleter {
  void operator()(apriltag_family_t* family) const { tag36h11_destroy(family); }
};
}  // namespace

cv::Ptr<cv::aruco::Dictionary> aruco_dictionary(std::string_view name) {
  for (const auto& [known, id] : kArucoNames) {
    if (known == name) return cv::aruco::Dictionary::get(id);
  }
  return nullptr;
}

apriltag_family_view tag36h11_view() {
  static const std::unique_ptr<apriltag_family_t, FamilyDeleter> family{tag36h11_create()};
  return {static_cast<int>(family->ncodes), static_cast<int>(family->nbits), family->width_at_border,
          family->codes, family->bit_x, family->bit_y};
}

std::string known_names() {
  std::string names;
  for (const auto& entry : kArucoNames) names += std::string(entry.first) + ", ";
  return names + "tag36h11";
}

}  // namespace detail

bool is_apriltag_dictionary(std::string_view name) { return name == "tag36h11"; }

std::string known_dictionaries() { return detail::known_names(); }

int dictionary_size(std::string_view name, std::string_view source) {
  if (is_apriltag_dictionary(name)) return detail::tag36h11_view().ncodes;
  if (auto dictionary = detail::aruco_dictionary(name)) return dictionary->bytesList.rows;
  throw Error(fmt::format("{} names the unknown marker dictionary `{}`; use one of {}.", source, name,
                          known_dictionaries()));
}

MarkerBits marker_bits(std::string_view dictionary, int id) {
  const int size = dictionary_size(dictionary, "the marker dictionary");
  if (id < 0 || id >= size) {
    throw Error(fmt::format("marker id {} is not in {} (ids 0 to {}); use a smaller board or a larger dictionary.",
                            id, dictionary, size - 1));
  }
  MarkerBits bits;
  if (is_apriltag_dictionary(dictionary)) {
    const detail::apriltag_family_view family = detail::tag36h11_view();
    // bit_x/bit_y count from the black border's outer corner, whose ring is cell 0.
    bits.cells = family.width_at_border;
    bits.black.assign(static_cast<std::size_t>(bits.cells * bits.cells), 1);
    const uint64_t code = family.codes[id];
    for (int i = 0; i < family.nbits; ++i) {
      const bool white = (code >> (family.nbits - 1 - i)) & uint64_t{1};
      if (white) bits.black[family.bit_y[i] * static_cast<unsigned>(bits.cells) + family.bit_x[i]] = 0;
    }
    return bits;
  }
  const auto aruco = detail::aruco_dictionary(dictionary);
  const cv::Mat data = cv::aruco::Dictionary::getBitsFromByteList(aruco->bytesList.rowRange(id, id + 1),
                                                                  aruco->markerSize);
  bits.cells = aruco->markerSize + 2;
  bits.black.assign(static_cast<std::size_t>(bits.cells * bits.cells), 1);
  for (int r = 0; r < aruco->markerSize; ++r) {
    for (int c = 0; c < aruco->markerSize; ++c) {
      if (data.at<unsigned char>(r, c)) bits.black[static_cast<std::size_t>((r + 1) * bits.cells + c + 1)] = 0;
    }
  }
  return bits;
}

}  // namespace ttool::scale
