// The board matcher's pair plan: camera poses from the board corners of each photo, and the
// pairs chosen by viewing angle around the tool, on a capture of three rings like the protocol's.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>
#include <set>

#include "board_scene_fixture.hpp"
#include "ttool/scan/board_pairs.hpp"

namespace {

using ttool::scale::Board;


const ttool::Camera kCamera = ttool::Camera::radial_tangential(1600, 1200, 1400, 1400, 799.5, 599.5, {-0.2, 0.05, 0, 0});


struct Capture {
  std::vector<std::string> names;
  std::map<std::string, Eigen::Vector3d> eyes;
  std::map<std::string, ttool::scale::BoardDetection> detections;
  Eigen::Vector3d target;
};

// Rings of 14, 14 and 12 photos at 25, 45 and 65 degrees above the board, aimed at a point
// 60 mm above its centre (the tool), with corner noise of `noise_px`.
Capture ring_capture(const Board& board, double noise_px) {
  Capture c;
  c.target = Eigen::Vector3d(board.size_mm.x() / 2, board.size_mm.y() / 2, -60);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, noise_px);
  const std::pair<double, int> rings[] = {{25, 14}, {45, 14}, {65, 12}};
  for (const auto& [elevation, count] : rings) {
    for (int k = 0; k < count; ++k) {
      const double az = 2 * M_PI * k / count, el = elevation * M_PI / 180;
      const Eigen::Vector3d eye =
          c.target + 400.0 * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), -std::sin(el));
      const std::string name = "ring" + std::to_string(static_cast<int>(elevation)) + "_" + std::to_string(k) + ".jpg";
      const Eigen::Isometry3d T = ttool::test::camera_looking_at(eye, c.target);
      ttool::scale::BoardDetection d;
      for (const auto& p : board.all_corners()) {
        const auto px = kCamera.project(T * p.position_mm);
        if (!px || !kCamera.contains(*px)) continue;
        d.corners.push_back({p.id, *px + Eigen::Vector2d(noise(rng), noise(rng))});
      }
      c.names.push_back(name);
      c.eyes.emplace(name, eye);
      c.detections.emplace(name, d);
    }
  }
  return c;
}

double view_angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& at) {
  return std::acos(std::clamp((a - at).normalized().dot((b - at).normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

TEST(BoardPairs, BoardCornersPlaceEveryCameraWithinAMillimetre) {
  const Board board = ttool::test::charuco_7x9_board();
  const Capture c = ring_capture(board, 0.3);
  const auto views = ttool::scan::board_views(c.detections, board, kCamera);
  ASSERT_EQ(views.size(), c.names.size());
  double worst = 0.0;
  for (const auto& [name, view] : views) worst = std::max(worst, (view.centre_mm - c.eyes.at(name)).norm());
  EXPECT_LT(worst, 1.0) << "camera centres from 0.3 px corner noise at 400 mm";
}

TEST(BoardPairs, PlanMatchesNearbyViewsOnlyAndStaysConnected) {
  const Board board = ttool::test::charuco_7x9_board();
  const Capture c = ring_capture(board, 0.3);
  ttool::scan::PairPlanOptions options;
  const auto plan = ttool::scan::plan_pairs(c.names, ttool::scan::board_views(c.detections, board, kCamera), options);
  EXPECT_EQ(plan.posed, 40);
  EXPECT_EQ(plan.unposed, 0);
  EXPECT_LT((plan.look_at_mm - c.target).norm(), 2.0) << "the point every photo aims at";
  const std::size_t all = c.names.size() * (c.names.size() - 1) / 2;
  EXPECT_LT(plan.pairs.size(), all / 2) << "a ring capture needs well under half of the exhaustive pairs";

  std::map<std::string, int> partners;
  std::map<std::string, std::string> component;  // union-find by name
  for (const auto& n : c.names) component[n] = n;
  auto root = [&](std::string n) {
    while (component[n] != n) n = component[n];
    return n;
  };
  int beyond_angle = 0;
  for (const auto& [a, b] : plan.pairs) {
    ++partners[a];
    ++partners[b];
    component[root(a)] = root(b);
    if (view_angle_deg(c.eyes.at(a), c.eyes.at(b), c.target) > options.max_angle_deg + 1.0) ++beyond_angle;
  }
  // Only the nearest-neighbour rule may add pairs beyond the angle, and the rings are dense
  // enough that it never needs to.
  EXPECT_EQ(beyond_angle, 0);
  std::set<std::string> roots;
  for (const auto& n : c.names) {
    EXPECT_GE(partners[n], options.min_neighbours) << n;
    roots.insert(root(n));
  }
  EXPECT_EQ(roots.size(), 1u) << "one connected matching graph";
}

TEST(BoardPairs, PhotoWithoutTheBoardIsMatchedWithEveryOther) {
  const Board board = ttool::test::charuco_7x9_board();
  Capture c = ring_capture(board, 0.3);
  const std::string hidden = c.names[5];
  c.detections[hidden].corners.clear();
  // One marker's four corners leave a flip ambiguity: not a pose either.
  const std::string one_marker = c.names[20];
  auto& corners = c.detections[one_marker].corners;
  corners.resize(4);
  const auto views = ttool::scan::board_views(c.detections, board, kCamera);
  EXPECT_EQ(views.count(hidden), 0u);
  EXPECT_EQ(views.count(one_marker), 0u);
  const auto plan = ttool::scan::plan_pairs(c.names, views);
  EXPECT_EQ(plan.posed, 38);
  EXPECT_EQ(plan.unposed, 2);
  int with_hidden = 0;
  for (const auto& [a, b] : plan.pairs) with_hidden += (a == hidden || b == hidden);
  EXPECT_EQ(with_hidden, static_cast<int>(c.names.size()) - 1);
}

TEST(BoardPairs, MisdetectedCornersDoNotMakeAPose) {
  const Board board = ttool::test::charuco_7x9_board();
  Capture c = ring_capture(board, 0.3);
  const std::string wrong = c.names[3];
  auto& corners = c.detections[wrong].corners;
  // Ids shuffled: the corners no longer sit where the board puts them.
  for (std::size_t k = 0; k + 7 < corners.size(); k += 2) std::swap(corners[k].pixel, corners[k + 7].pixel);
  const auto views = ttool::scan::board_views(c.detections, board, kCamera);
  EXPECT_EQ(views.count(wrong), 0u);
  EXPECT_EQ(views.size(), c.names.size() - 1);
}

}  // namespace
