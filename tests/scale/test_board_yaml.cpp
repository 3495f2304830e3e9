#include <gtest/gtest.h>

#include "board_fixtures.hpp"
#include "test_data.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"
#include "ttool/scale/board_yaml.hpp"

namespace {

using namespace ttool::scale;
using ttool::scale::test::spec_of;

double max_corner_difference(const Board& a, const Board& b) {
  const auto ca = a.all_corners(), cb = b.all_corners();
  EXPECT_EQ(ca.size(), cb.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < std::min(ca.size(), cb.size()); ++i) {
    EXPECT_EQ(ca[i].id, cb[i].id);
    worst = std::max(worst, (ca[i].position_mm - cb[i].position_mm).norm());
  }
  return worst;
}

TEST(BoardYaml, RoundTripKeepsEveryFieldAndCorner) {
  BoardSpec measured = spec_of(BoardLayout::Charuco, 7, 5, 36.3, 27.1);
  measured.measured_square_mm = 36.17;
  for (const BoardSpec& spec : {spec_of(BoardLayout::Charuco, 7, 5, 40, 20), measured,
                                spec_of(BoardLayout::AprilTagGrid, 4, 6, 30, 22.5)}) {
    const Board board = make_board(spec);
    const std::string text = to_board_yaml(board);
    const Board back = parse_board_yaml(text, "round trip");
    EXPECT_EQ(back.spec.layout, board.spec.layout);
    EXPECT_EQ(back.spec.rows, board.spec.rows);
    EXPECT_EQ(back.spec.cols, board.spec.cols);
    EXPECT_EQ(back.spec.square_mm, board.spec.square_mm);
    EXPECT_EQ(back.spec.marker_mm, board.spec.marker_mm);
    EXPECT_EQ(back.spec.dictionary, board.spec.dictionary);
    EXPECT_EQ(back.spec.measured_square_mm, board.spec.measured_square_mm);
    EXPECT_NEAR(back.scale_correction, board.scale_correction, 1e-12);
    EXPECT_LT(max_corner_difference(board, back), 1e-9);
    EXPECT_EQ(to_board_yaml(back), text) << "writing what was read gives the same bytes";
  }
}

TEST(BoardYaml, MeasuredSquareIsRecordedBesideTheNominal) {
  BoardSpec spec = spec_of(BoardLayout::Charuco, 7, 5, 40, 20);
  spec.measured_square_mm = 39.8;
  const std::string text = to_board_yaml(make_board(spec));
  EXPECT_NE(text.find("square_mm: 40\n"), std::string::npos) << text.substr(0, 400);
  EXPECT_NE(text.find("measured_square_mm: 39.8\n"), std::string::npos);
  EXPECT_NE(text.find("scale_correction: 0.995\n"), std::string::npos);
  // Chessboard corner 0 sits one square from the origin on both axes: 39.8 mm once measured.
  EXPECT_NE(text.find("- {id: 0, xyz_mm: [39.8, 39.8, 0]}"), std::string::npos);
}

TEST(BoardYaml, FileWrittenAndReadBack) {
  const auto dir = ttool::test::scratch_dir("board_yaml");
  const Board board = make_board(spec_of(BoardLayout::AprilTagGrid, 2, 3, 25, 18));
  write_board_yaml(board, dir / "board.yaml");
  const Board back = read_board_yaml(dir / "board.yaml");
  EXPECT_LT(max_corner_difference(board, back), 1e-9);
}

TEST(BoardYaml, EditedCoordinatesWinOverTheLayout) {
  const Board board = make_board(spec_of(BoardLayout::AprilTagGrid, 1, 2, 25, 18));
  std::string text = to_board_yaml(board);
  const std::string from = "corners_mm: [[3.5, 3.5, 0]";
  ASSERT_NE(text.find(from), std::string::npos) << text;
  text.replace(text.find(from), from.size(), "corners_mm: [[3.6, 3.4, 0.1]");
  const Board edited = parse_board_yaml(text, "edited");
  EXPECT_EQ(edited.markers[0].corners_mm[0], Eigen::Vector3d(3.6, 3.4, 0.1));
}

void expect_error(const std::string& text, const std::string& word) {
  try {
    parse_board_yaml(text, "bad.yaml");
    FAIL() << "no error for " << word;
  } catch (const ttool::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find(word), std::string::npos) << what;
  }
}

TEST(BoardYaml, BadFilesNameTheFileAndField) {
  const std::string good = to_board_yaml(make_board(spec_of(BoardLayout::Charuco, 3, 3, 40, 20)));
  expect_error("format: something-else\n", "ttool board file");
  expect_error("[1, 2", "not valid YAML");
  std::string no_rows = good;
  no_rows.erase(no_rows.find("rows: 3\n"), 8);
  expect_error(no_rows, "`rows`");
  std::string bad_point = good;
  bad_point.replace(bad_point.find("xyz_mm: [40"), 11, "xyz_mm: [x");
  expect_error(bad_point, "not a number");
  std::string bad_layout = good;
  bad_layout.replace(bad_layout.find("layout: charuco"), 15, "layout: hexagon");
  expect_error(bad_layout, "hexagon");
}

}  // namespace
