// The board looked for before structure from motion, on the real ChArUco photos
// (shared/data/markers/charuco: 5 x 7 squares of 40 mm, 20 mm markers, DICT_6X6_250).
#include <gtest/gtest.h>

#include "test_data.hpp"
#include "ttool/core/error.hpp"
#include "ttool/scan/board_check.hpp"

namespace {

using ttool::scale::Board;
using ttool::scale::BoardLayout;
using ttool::scale::BoardSpec;

Board charuco(int rows, int cols, double square, double marker, const std::string& dict) {
  BoardSpec s;
  s.layout = BoardLayout::Charuco;
  s.rows = rows;
  s.cols = cols;
  s.square_mm = square;
  s.marker_mm = marker;
  s.dictionary = dict;
  return ttool::scale::make_board(s);
}

const std::vector<std::string> kPhotos{"choriginal.jpg", "chocclusion_original.jpg"};

std::string error_of(const std::filesystem::path& dir, const Board& board) {
  try {
    ttool::scan::check_board_in_photos(dir, kPhotos, board, "wrong/board.yaml");
  } catch (const ttool::Error& e) {
    return e.what();
  }
  return "";
}

TEST(BoardCheck, PrintedBoardIsFoundInBothPhotosAndFitsItsLayout) {
  TTOOL_REAL_DATA_OR_SKIP(data);
  const auto dir = data / "markers" / "charuco";
  const auto check = ttool::scan::check_board_in_photos(dir, kPhotos, charuco(7, 5, 40, 20, "DICT_6X6_250"), "board.yaml");
  EXPECT_EQ(check.photos_with_markers, 2);
  EXPECT_EQ(check.foreign_markers_seen, 0);
  EXPECT_EQ(check.detections.at("choriginal.jpg").chessboard_corners, 24);
  EXPECT_GT(check.layout_groups, 20);
  std::printf("[ measured ] real charuco photos: %d markers, local layout misfit %.3f of a marker side over %d groups\n",
              check.markers_seen, check.layout_residual, check.layout_groups);
  EXPECT_LT(check.layout_residual, 0.1);
}

TEST(BoardCheck, WrongDictionaryNamesTheOneThePhotosShow) {
  TTOOL_REAL_DATA_OR_SKIP(data);
  const std::string e = error_of(data / "markers" / "charuco", charuco(7, 5, 40, 20, "DICT_4X4_50"));
  EXPECT_NE(e.find("wrong/board.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("DICT_6X6"), std::string::npos) << e;
}

TEST(BoardCheck, WrongMarkerSizeIsAMisfit) {
  TTOOL_REAL_DATA_OR_SKIP(data);
  const std::string e = error_of(data / "markers" / "charuco", charuco(7, 5, 40, 30, "DICT_6X6_250"));
  EXPECT_NE(e.find("do not sit where"), std::string::npos) << e;
}

TEST(BoardCheck, WrongRowsAndColumnsAreCaught) {
  TTOOL_REAL_DATA_OR_SKIP(data);
  // Fewer squares than printed: most ids seen are not on the board.
  const std::string smaller = error_of(data / "markers" / "charuco", charuco(3, 3, 40, 20, "DICT_6X6_250"));
  EXPECT_NE(smaller.find("ids the board does not hold"), std::string::npos) << smaller;
  // More columns than printed: the same ids sit elsewhere.
  const std::string wider = error_of(data / "markers" / "charuco", charuco(7, 7, 40, 20, "DICT_6X6_250"));
  EXPECT_NE(wider.find("do not sit where"), std::string::npos) << wider;
}

TEST(BoardCheck, PhotosWithoutMarkersAreAClearError) {
  TTOOL_REAL_DATA_OR_SKIP(data);
  try {
    ttool::scan::check_board_in_photos(data / "sfm" / "kermit", {"kermit000.jpg", "kermit001.jpg", "kermit002.jpg"},
                                       charuco(7, 5, 40, 20, "DICT_6X6_250"), "board.yaml");
    FAIL() << "a board was found in the kermit photos";
  } catch (const ttool::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no marker of the board"), std::string::npos) << e.what();
  }
}

}  // namespace
