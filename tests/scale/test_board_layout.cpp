// Board layouts against OpenCV's CharucoBoard and AprilTag's own tag images.
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <gtest/gtest.h>

#include <cstdlib>

#include <opencv2/aruco/charuco.hpp>

#include "ttool/core/error.hpp"
#include "ttool/scale/board.hpp"
#include "ttool/scale/marker_codes.hpp"

namespace {

using namespace ttool::scale;

BoardSpec charuco_spec(int rows, int cols, double square, double marker) {
  BoardSpec s;
  s.layout = BoardLayout::Charuco;
  s.rows = rows;
  s.cols = cols;
  s.square_mm = square;
  s.marker_mm = marker;
  return s;
}

TEST(BoardLayout, CharucoMatchesOpenCvCharucoBoard) {
  for (const auto& [rows, cols] : {std::pair{7, 5}, std::pair{6, 9}, std::pair{5, 5}}) {
    const Board board = make_board(charuco_spec(rows, cols, 36.5, 27.25));
    const auto cv_board = cv::aruco::CharucoBoard::create(cols, rows, 36.5f, 27.25f,
                                                          cv::aruco::Dictionary::get(cv::aruco::DICT_6X6_250));
    ASSERT_EQ(board.markers.size(), cv_board->ids.size());
    ASSERT_EQ(board.chessboard_corners.size(), cv_board->chessboardCorners.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < board.markers.size(); ++i) {
      EXPECT_EQ(board.markers[i].id, cv_board->ids[i]);
      for (int k = 0; k < 4; ++k) {
        const cv::Point3f& p = cv_board->objPoints[i][static_cast<std::size_t>(k)];
        worst = std::max(worst, (board.markers[i].corners_mm[k] - Eigen::Vector3d(p.x, p.y, p.z)).norm());
      }
    }
    for (std::size_t i = 0; i < board.chessboard_corners.size(); ++i) {
      EXPECT_EQ(board.chessboard_corners[i].id, static_cast<int>(i));
      const cv::Point3f& p = cv_board->chessboardCorners[i];
      worst = std::max(worst, (board.chessboard_corners[i].position_mm - Eigen::Vector3d(p.x, p.y, p.z)).norm());
    }
    EXPECT_LT(worst, 1e-4) << rows << "x" << cols;  // OpenCV keeps float coordinates
    EXPECT_DOUBLE_EQ(board.size_mm.x(), cols * 36.5);
    EXPECT_DOUBLE_EQ(board.size_mm.y(), rows * 36.5);
  }
}

TEST(BoardLayout, ArucoBitsMatchOpenCvDrawMarker) {
  const auto dict = cv::aruco::Dictionary::get(cv::aruco::DICT_6X6_250);
  for (int id : {0, 1, 17, 249}) {
    const MarkerBits bits = marker_bits("DICT_6X6_250", id);
    ASSERT_EQ(bits.cells, 8);
    cv::Mat drawn;
    cv::aruco::drawMarker(dict, id, 8, drawn, 1);
    for (int r = 0; r < 8; ++r) {
      for (int c = 0; c < 8; ++c) EXPECT_EQ(bits.is_black(r, c), drawn.at<unsigned char>(r, c) == 0) << id << " " << r << "," << c;
    }
  }
}

TEST(BoardLayout, Tag36h11BitsMatchAprilTagImages) {
  apriltag_family_t* family = tag36h11_create();
  for (int id : {0, 1, 42, 586}) {
    const MarkerBits bits = marker_bits("tag36h11", id);
    ASSERT_EQ(bits.cells, 8);
    image_u8_t* image = apriltag_to_image(family, id);
    ASSERT_EQ(image->width, 10);
    for (int r = 0; r < 10; ++r) {
      for (int c = 0; c < 10; ++c) {
        const bool black = image->buf[r * image->stride + c] == 0;
        if (r == 0 || c == 0 || r == 9 || c == 9) EXPECT_FALSE(black) << "white ring";
        else EXPECT_EQ(bits.is_black(r - 1, c - 1), black) << id << " " << r << "," << c;
      }
    }
    // libapriltag 3.3 does not export image_u8_destroy; the image is two calloc'ed blocks.
    std::free(image->buf);
    std::free(image);
  }
  tag36h11_destroy(family);
}

TEST(BoardLayout, AprilTagGridCentresTagsInCells) {
  BoardSpec s;
  s.layout = BoardLayout::AprilTagGrid;
  s.rows = 3;
  s.cols = 4;
  s.square_mm = 40;
  s.marker_mm = 30;
  const Board board = make_board(s);
  EXPECT_EQ(board.spec.dictionary, "tag36h11");
  ASSERT_EQ(board.markers.size(), 12u);
  EXPECT_TRUE(board.chessboard_corners.empty());
  const BoardMarker& m = board.markers[6];  // row 1, col 2
  EXPECT_EQ(m.id, 6);
  EXPECT_DOUBLE_EQ(m.corners_mm[0].x(), 2 * 40 + 5);
  EXPECT_DOUBLE_EQ(m.corners_mm[0].y(), 40 + 5);
  EXPECT_DOUBLE_EQ(m.corners_mm[2].x(), 2 * 40 + 35);
  EXPECT_DOUBLE_EQ(m.corners_mm[2].y(), 40 + 35);
  EXPECT_EQ(board.all_corners().size(), 48u);
}

TEST(BoardLayout, MeasuredSquareScalesEveryCoordinate) {
  BoardSpec s = charuco_spec(7, 5, 40, 20);
  const Board nominal = make_board(s);
  s.measured_square_mm = 39.8;
  const Board measured = make_board(s);
  EXPECT_DOUBLE_EQ(measured.scale_correction, 39.8 / 40);
  const auto a = nominal.all_corners(), b = measured.all_corners();
  ASSERT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    worst = std::max(worst, (b[i].position_mm - a[i].position_mm * (39.8 / 40)).norm());
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_DOUBLE_EQ(measured.size_mm.x(), 5 * 39.8);
  EXPECT_DOUBLE_EQ(measured.spec.square_mm, 40);  // the nominal value is kept beside the measured one
}

void expect_error_mentions(const BoardSpec& spec, const std::string& word) {
  try {
    make_board(spec);
    FAIL() << "no error; expected one mentioning " << word;
  } catch (const ttool::Error& e) {
    EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
  }
}

TEST(BoardLayout, BadSpecsAreOneClearSentence) {
  expect_error_mentions(charuco_spec(7, 5, 40, 39), "--marker");
  expect_error_mentions(charuco_spec(1, 5, 40, 20), "--rows");
  expect_error_mentions(charuco_spec(7, 5, -1, 20), "--square");
  BoardSpec s = charuco_spec(7, 5, 40, 20);
  s.dictionary = "DICT_9X9_1";
  expect_error_mentions(s, "--dict");
  s.dictionary = "tag36h11";
  expect_error_mentions(s, "--dict");
  s = charuco_spec(20, 20, 40, 20);
  s.dictionary = "DICT_4X4_50";
  expect_error_mentions(s, "needs 200 markers");
  s = charuco_spec(7, 5, 40, 20);
  s.measured_square_mm = 4.0;
  expect_error_mentions(s, "--measured-square");
}

}  // namespace
