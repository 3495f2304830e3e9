// Triangulation, similarity and scale on synthetic photos through the TTool lens: 0.3 px noise,
// 2 % gross outliers, one mislabelled corner and an unknown SfM similarity.
#include <gtest/gtest.h>

#include <cstdio>

#include "board_fixtures.hpp"
#include "synthetic_scene.hpp"
#include "ttool/core/error.hpp"
#include "ttool/scale/scale_estimate.hpp"

namespace {

using namespace ttool::scale;
using ttool::scale::test::make_scene;
using ttool::scale::test::SceneOptions;
using ttool::scale::test::spec_of;

constexpr double kTrueMmPerUnit = 273.4;

Board test_board() { return make_board(spec_of(BoardLayout::Charuco, 7, 9, 30, 22)); }

std::map<int, Eigen::Vector3d> corners_of(const Board& board) {
  std::map<int, Eigen::Vector3d> points;
  for (const BoardPoint& c : board.all_corners()) points[c.id] = c.position_mm;
  return points;
}

TEST(Triangulation, RecoversPointsAndGatesGrossObservations) {
  const Board board = test_board();
  const auto truth = corners_of(board);
  const auto scene = make_scene(truth, SceneOptions{});
  const Triangulation tri = triangulate(scene.views);
  ASSERT_GT(tri.points.size(), 150u);
  int rejected = 0;
  double worst_mm = 0.0, sq = 0.0;
  for (const TriangulatedPoint& p : tri.points) {
    const Eigen::Vector3d in_mm = scene.board_to_sfm.inverse().apply(p.position);
    worst_mm = std::max(worst_mm, (in_mm - truth.at(p.id)).norm());
    sq += (in_mm - truth.at(p.id)).squaredNorm();
    rejected += p.views_rejected;
  }
  std::printf("[ measured ] %zu points from %d observations (%d gross): error RMS %.3f mm, max %.3f mm; %d observations "
              "gated; pooled noise %.3f px\n",
              tri.points.size(), scene.observations, scene.gross, std::sqrt(sq / tri.points.size()), worst_mm, rejected,
              tri.pooled_sigma_px);
  EXPECT_LT(worst_mm, 0.6);
  EXPECT_GE(rejected, scene.gross * 9 / 10);
  EXPECT_LE(rejected, scene.gross + scene.observations / 200);
  EXPECT_NEAR(tri.pooled_sigma_px, 0.3, 0.05);
}

TEST(ScaleEstimate, BoardScaleRecoveredWithinTwoHundredthsOfAPercent) {
  const Board board = test_board();
  auto points = corners_of(board);
  // One corner printed (or labelled) wrong by 12 mm: consistent in every photo, so only the
  // similarity fit can reject it.
  const int mislabelled = marker_corner_id(7, 2);
  points[mislabelled] += Eigen::Vector3d(12, 0, 0);
  const auto scene = make_scene(points, SceneOptions{});
  const ScaleEstimate est = estimate_scale_from_board(board, scene.views);
  const double rel = est.mm_per_unit / kTrueMmPerUnit - 1.0;
  std::printf("[ measured ] scale %.5f mm/unit (truth %.1f): error %+.4f %%; %.1f %% CI [%.5f, %.5f], half-width %.4f %% "
              "= %.3f mm on a 250 mm chainsaw bar; residual RMS %.3f mm; %d of %d corners used, %zu outliers\n",
              est.mm_per_unit, kTrueMmPerUnit, 100 * rel, 100 * est.confidence, est.ci_low, est.ci_high,
              100 * est.relative_half_width(), est.length_error_mm(250), est.rms_mm, est.corners_used,
              est.corners_triangulated, est.outlier_ids.size());
  EXPECT_LT(std::abs(rel), 2e-4);
  EXPECT_LE(est.ci_low, kTrueMmPerUnit);
  EXPECT_GE(est.ci_high, kTrueMmPerUnit);
  EXPECT_LT(est.relative_half_width(), 5e-4);
  EXPECT_LT(est.rms_mm, 0.3);
  EXPECT_NE(std::find(est.outlier_ids.begin(), est.outlier_ids.end(), mislabelled), est.outlier_ids.end());
  EXPECT_LE(est.outlier_ids.size(), 3u);
  // The similarity puts the board back on z = 0 in its own frame.
  const Similarity truth_inverse = scene.board_to_sfm.inverse();
  for (const auto& [id, p] : corners_of(board)) {
    if (id == mislabelled) continue;
    const Eigen::Vector3d sfm = scene.board_to_sfm.apply(p);
    EXPECT_LT((est.sfm_to_board.apply(sfm) - truth_inverse.apply(sfm)).norm(), 0.2) << id;
  }
}

TEST(ScaleEstimate, BootstrapIntervalCoversTheTruth) {
  const Board board = make_board(spec_of(BoardLayout::Charuco, 5, 7, 30, 22));
  const auto points = corners_of(board);
  int covered = 0, trials = 20;
  double mean_half_width = 0.0;
  for (int t = 0; t < trials; ++t) {
    SceneOptions o;
    o.views = 8;
    o.seed = 100 + static_cast<std::uint64_t>(t);
    ScaleOptions options;
    options.bootstrap_resamples = 400;
    const ScaleEstimate est = estimate_scale_from_board(board, make_scene(points, o).views, options);
    covered += est.ci_low <= kTrueMmPerUnit && kTrueMmPerUnit <= est.ci_high;
    mean_half_width += est.relative_half_width() / trials;
  }
  std::printf("[ measured ] 95 %% bootstrap interval covered the true scale in %d of %d scenes (mean half-width %.4f %%)\n",
              covered, trials, 100 * mean_half_width);
  EXPECT_GE(covered, 16);  // P(<= 15 of 20 | 95 %) = 0.3 %
}

TEST(ScaleEstimate, TooFewCornersIsOneClearSentence) {
  const Board board = test_board();
  std::map<int, Eigen::Vector3d> few;
  for (int id : {0, 1, 2, 8, 9}) few[id] = board.chessboard_corners[static_cast<std::size_t>(id)].position_mm;
  SceneOptions o;
  o.views = 3;
  o.gross_fraction = 0;
  for (const auto& views : {make_scene(few, o).views, std::vector<View>(1, make_scene(corners_of(board), o).views[0])}) {
    try {
      estimate_scale_from_board(board, views);
      FAIL() << "no error";
    } catch (const ttool::Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("only "), std::string::npos) << what;
      EXPECT_NE(what.find("8 are needed"), std::string::npos) << what;
      EXPECT_NE(what.find("take more photos"), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
}

// Loose markers (50 mm) on a table, two pairs of them at measured distances.
std::map<int, Eigen::Vector3d> table_markers(const std::map<int, Eigen::Vector2d>& centres) {
  std::map<int, Eigen::Vector3d> points;
  const Eigen::Vector2d offsets[4] = {{-25, -25}, {25, -25}, {25, 25}, {-25, 25}};
  for (const auto& [marker, c] : centres) {
    for (int k = 0; k < 4; ++k) {
      points[marker_corner_id(marker, k)] = Eigen::Vector3d(c.x() + offsets[k].x(), c.y() + offsets[k].y(), 0);
    }
  }
  return points;
}

const std::map<int, Eigen::Vector2d> kTable = {{3, {0, 0}}, {40, {583.2, 171.5}}, {5, {60, 380}}, {6, {520, -90}}};

std::vector<ScaleBar> table_bars() {
  return {{3, 40, (kTable.at(3) - kTable.at(40)).norm()}, {5, 6, (kTable.at(5) - kTable.at(6)).norm()}};
}

TEST(ScaleEstimate, ScaleBarsGiveTheScaleAndAnHonestInterval) {
  SceneOptions o;
  o.min_distance_mm = 700;
  o.max_distance_mm = 900;
  o.gross_fraction = 0.01;
  const auto scene = make_scene(table_markers(kTable), o);
  const ScaleBarEstimate est = estimate_scale_from_bars(scene.views, table_bars());
  const double rel = est.mm_per_unit / kTrueMmPerUnit - 1.0;
  std::printf("[ measured ] scale bars: %.5f mm/unit, error %+.4f %%, sigma %.4f %%, 95 %% CI half-width %.4f %% (%.3f mm "
              "on 250 mm); noise %.3f px; bar residuals %+.3f, %+.3f mm\n",
              est.mm_per_unit, 100 * rel, 100 * est.sigma / est.mm_per_unit, 100 * est.relative_half_width(),
              est.length_error_mm(250), est.pixel_sigma, est.bars[0].residual_mm, est.bars[1].residual_mm);
  ASSERT_EQ(est.bars.size(), 2u);
  EXPECT_LT(std::abs(rel), 5e-4);
  EXPECT_LE(est.ci_low, kTrueMmPerUnit);
  EXPECT_GE(est.ci_high, kTrueMmPerUnit);
  EXPECT_NEAR(est.pixel_sigma, 0.3, 0.06);
  for (const ScaleBarResult& bar : est.bars) EXPECT_LT(std::abs(bar.residual_mm), 0.5);
}

TEST(ScaleEstimate, ScaleBarIntervalCoversTheTruth) {
  int covered = 0;
  const int trials = 20;
  for (int t = 0; t < trials; ++t) {
    SceneOptions o;
    o.views = 10;
    o.min_distance_mm = 700;
    o.max_distance_mm = 900;
    o.gross_fraction = 0;
    o.seed = 500 + static_cast<std::uint64_t>(t);
    const ScaleBarEstimate est = estimate_scale_from_bars(make_scene(table_markers(kTable), o).views, table_bars());
    covered += est.ci_low <= kTrueMmPerUnit && kTrueMmPerUnit <= est.ci_high;
  }
  std::printf("[ measured ] 95 %% scale-bar interval covered the true scale in %d of %d scenes\n", covered, trials);
  EXPECT_GE(covered, 16);
}

TEST(ScaleEstimate, ScaleBarWithAnUnseenMarkerNamesIt) {
  SceneOptions o;
  o.views = 10;
  o.min_distance_mm = 700;
  o.max_distance_mm = 900;
  const auto scene = make_scene(table_markers(kTable), o);
  try {
    estimate_scale_from_bars(scene.views, {{3, 77, 100.0}});
    FAIL() << "no error";
  } catch (const ttool::Error& e) {
    EXPECT_NE(std::string(e.what()).find("marker 77"), std::string::npos) << e.what();
  }
  EXPECT_THROW(estimate_scale_from_bars(scene.views, {{3, 40, -1.0}}), ttool::Error);
}

TEST(ScaleEstimate, NormalQuantile) {
  EXPECT_NEAR(two_sided_normal_quantile(0.95), 1.959964, 1e-6);
  EXPECT_NEAR(two_sided_normal_quantile(0.6826894921), 1.0, 1e-6);
  EXPECT_THROW(two_sided_normal_quantile(1.5), ttool::Error);
}

}  // namespace
