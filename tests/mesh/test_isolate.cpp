// Isolation on exact silhouettes of convex parts: a Ø16 hexagonal "bit" standing in a 32 mm
// square, 30 mm high stand block on the board, with a clutter cube beside it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "test_visual_hull_fixtures.hpp"
#include "ttool/core/error.hpp"
#include "ttool/mesh/isolate.hpp"

namespace tmesh = ttool::mesh;
namespace tt = ttool::test;

namespace {

constexpr double kStandTop = 30.0;  // height above the board
constexpr double kRadius = 8.0;     // the hexagon's circumradius

struct StandScene {
  tt::ConvexSolid bit = tt::vertical_prism(6, kRadius, -5.0, -110.0, Eigen::Vector2d::Zero());
  tt::ConvexSolid stand = tt::box_solid(Eigen::Vector3d(-16, -16, -kStandTop), Eigen::Vector3d(16, 16, 0));
  tt::ConvexSolid clutter = tt::box_solid(Eigen::Vector3d(36, -50, -12), Eigen::Vector3d(48, -38, 0));
  tt::RingCameras rings = tt::capture_rings(Eigen::Vector3d(0, 0, -55), 400.0, 800, 800, 1400.0, {25.0, 45.0, 65.0}, 8, 5);
  Eigen::AlignedBox3d bounds{Eigen::Vector3d(-60, -60, -125), Eigen::Vector3d(60, 60, -0.5)};

  // Isolation reads the 1 mm occupancy; 1 mm points are plenty to check which ones it keeps.
  tmesh::CarvedHull carve(const std::vector<tt::ConvexSolid>& solids, double voxel = 1.0) const {
    tmesh::HullOptions o;
    o.bounds_mm = bounds;
    o.voxel_mm = voxel;
    return tmesh::carve_visual_hull(tt::hull_views(solids, rings), o);
  }
};

const StandScene& stand_scene() {
  static const StandScene scene;
  return scene;
}

double height(const Eigen::Vector3d& p) { return -p.z(); }
double radial(const Eigen::Vector3d& p) { return std::hypot(p.x(), p.y()); }

}  // namespace

TEST(Isolate, CutsTheStandAtItsNeckAndDropsClutter) {
  const StandScene& scene = stand_scene();
  const tmesh::CarvedHull hull = scene.carve({scene.bit, scene.stand, scene.clutter});
  const tmesh::IsolatedTool tool = tmesh::isolate_tool_head(hull, tmesh::IsolationOptions{});
  std::printf("[ isolate  ] %zu of %zu points kept; stand face %.2f mm, cut %.2f mm; %zu parts dropped\n", tool.points.size(),
              hull.points.size(), tool.stand_face_height_mm, tool.stand_top_height_mm, tool.components_dropped);
  std::printf("[ isolate  ] section areas from %.1f mm:", tool.profile_base_height_mm);
  for (std::size_t b = 0; b < tool.section_area_mm2.size() && b < 70; ++b) std::printf(" %.0f", tool.section_area_mm2[b]);
  std::printf("\n");
  ASSERT_TRUE(tool.stand_found);
  EXPECT_NEAR(tool.stand_face_height_mm, kStandTop, 1.5);
  // Cameras 25° above the board see past the bit onto the face, so a roof of uncarvable volume
  // stands on the face up to its diagonal (45 mm) · tan 25° = 21 mm: the cut lies between.
  EXPECT_GT(tool.stand_top_height_mm, kStandTop);
  EXPECT_LT(tool.stand_top_height_mm, kStandTop + 22.0);
  EXPECT_GE(tool.components_dropped, 1u);
  ASSERT_EQ(tool.points.size(), tool.normals.size());
  double top = 0.0;
  double widest = 0.0;
  std::size_t near_clutter = 0;
  for (const auto& p : tool.points) {
    EXPECT_GE(height(p), tool.stand_top_height_mm);
    top = std::max(top, height(p));
    if (height(p) > tool.stand_top_height_mm + 2.0) widest = std::max(widest, radial(p));
    if (p.x() > 30.0) ++near_clutter;
  }
  std::printf("[ isolate  ] kept top %.2f mm (bit top 110), widest radius 2 mm above the cut %.2f mm (hexagon 8)\n", top, widest);
  EXPECT_EQ(near_clutter, 0u);
  EXPECT_GT(top, 109.0);
  EXPECT_LT(widest, kRadius * 1.1);  // no skirt of roof left on the bit
  // Every kept point is a hull point.
  EXPECT_LT(tool.points.size(), hull.points.size());
}

TEST(Isolate, WithoutAStandKeepsTheWholeToolAndDropsClutter) {
  const StandScene& scene = stand_scene();
  const tmesh::CarvedHull hull = scene.carve({scene.bit, scene.clutter});
  const tmesh::IsolatedTool tool = tmesh::isolate_tool_head(hull, tmesh::IsolationOptions{});
  std::printf("[ isolate  ] no stand: %zu of %zu points kept, %zu parts dropped\n", tool.points.size(), hull.points.size(),
              tool.components_dropped);
  EXPECT_FALSE(tool.stand_found);
  EXPECT_EQ(tool.stand_top_height_mm, 0.0);
  EXPECT_EQ(tool.components_dropped, 1u);
  std::size_t clutter_points = 0;
  for (const auto& p : hull.points) clutter_points += p.x() > 30.0 ? 1 : 0;
  EXPECT_GT(clutter_points, 100u);
  // Every hull point off the clutter is kept; the gap fill may add occupancy faces on top.
  EXPECT_EQ(tool.points.size() - tool.gap_points_added, hull.points.size() - clutter_points);
}

TEST(Isolate, RejectsAnEmptyHullAndABadUpDirection) {
  tmesh::CarvedHull empty;
  EXPECT_THROW(tmesh::isolate_tool_head(empty, tmesh::IsolationOptions{}), ttool::Error);
  const StandScene& scene = stand_scene();
  const tmesh::CarvedHull hull = scene.carve({scene.bit}, 2.0);
  tmesh::IsolationOptions o;
  o.up = Eigen::Vector3d::Zero();
  try {
    tmesh::isolate_tool_head(hull, o);
    ADD_FAILURE() << "a zero up direction was accepted";
  } catch (const ttool::Error& e) {
    EXPECT_NE(std::string(e.what()).find("IsolationOptions::up"), std::string::npos);
  }
}

// A bit whose head (Ø44) is wider than its 32 mm stand: the automatic rule ("a wide block at the
// bottom") cannot see the stand, so the user gives its measured height.
TEST(Isolate, CutsFlatAtAGivenStandHeightUnderAHeadWiderThanTheStand) {
  const StandScene& scene = stand_scene();
  constexpr double kShank = 6.0, kHead = 22.0, kHeadBottom = 75.0, kTop = 95.0;
  const tt::ConvexSolid shank = tt::vertical_prism(6, kShank, -5.0, -kHeadBottom, Eigen::Vector2d::Zero());
  const tt::ConvexSolid head = tt::vertical_prism(12, kHead, -kHeadBottom, -kTop, Eigen::Vector2d::Zero());
  const tmesh::CarvedHull hull = scene.carve({shank, head, scene.stand, scene.clutter});
  const tmesh::IsolatedTool automatic = tmesh::isolate_tool_head(hull, tmesh::IsolationOptions{});
  std::printf("[ isolate  ] head wider than the stand, automatic: stand %s, cut %.2f mm\n",
              automatic.stand_found ? "found" : "not found", automatic.stand_top_height_mm);
  tmesh::IsolationOptions given;
  given.stand_height_mm = kStandTop;
  const tmesh::IsolatedTool tool = tmesh::isolate_tool_head(hull, given);
  std::printf("[ isolate  ] given %.1f mm: cut %.2f mm, roof trimmed up to %.2f mm, %zu side and %zu cap points added\n",
              kStandTop, tool.stand_top_height_mm, tool.roof_trim_top_height_mm, tool.side_points_added,
              tool.cap_points_added);
  ASSERT_TRUE(tool.stand_found);
  EXPECT_TRUE(tool.stand_height_given);
  EXPECT_NEAR(tool.stand_top_height_mm, kStandTop, hull.voxel_mm);
  ASSERT_FALSE(tool.points.empty());
  double lowest = 1e9, top = 0.0, widest_shank = 0.0, widest_head = 0.0, widest_cap = 0.0, widest_shank_at = 0.0;
  std::size_t cap = 0;
  for (const auto& p : tool.points) {
    lowest = std::min(lowest, height(p));
    top = std::max(top, height(p));
    if (height(p) < kStandTop + 0.5 * hull.voxel_mm) {
      ++cap;
      widest_cap = std::max(widest_cap, radial(p));
    } else if (height(p) < kHeadBottom - 25.0) {  // the head casts an uncarvable skirt of its own below it
      if (radial(p) > widest_shank) widest_shank_at = height(p);
      widest_shank = std::max(widest_shank, radial(p));
    } else {
      widest_head = std::max(widest_head, radial(p));
    }
  }
  std::printf("[ isolate  ] lowest %.2f, top %.2f; widest radius: cut face %.2f, shank %.2f at %.2f (hexagon %.0f), head "
              "%.2f (%.0f)\n",
              lowest, top, widest_cap, widest_shank, widest_shank_at, kShank, widest_head, kHead);
  std::printf("[ isolate  ] section areas from %.1f mm:", tool.profile_base_height_mm);
  for (std::size_t b = 0; b < tool.section_area_mm2.size(); ++b) std::printf(" %.0f", tool.section_area_mm2[b]);
  std::printf("\n");
  // The model starts at the given height, within one voxel, and its cut face is closed.
  EXPECT_NEAR(lowest, kStandTop, hull.voxel_mm);
  EXPECT_GT(cap, 20u);
  EXPECT_LT(widest_cap, kShank * 1.1);
  // No roof skirt on the shank, and the head is whole.
  EXPECT_LT(widest_shank, kShank * 1.1);
  EXPECT_GT(widest_head, kHead * 0.95);
  EXPECT_GT(top, kTop - 1.0);
  for (const auto& p : tool.points) EXPECT_LT(p.x(), 30.0) << "a clutter point was kept";
}

TEST(Isolate, RejectsANegativeStandHeightAndOneAboveTheTool) {
  const StandScene& scene = stand_scene();
  const tmesh::CarvedHull hull = scene.carve({scene.bit, scene.stand}, 2.0);
  tmesh::IsolationOptions o;
  o.stand_height_mm = -3.0;
  EXPECT_THROW(tmesh::isolate_tool_head(hull, o), ttool::Error);
  o.stand_height_mm = 500.0;
  try {
    tmesh::isolate_tool_head(hull, o);
    ADD_FAILURE() << "a stand higher than the tool was accepted";
  } catch (const ttool::Error& e) {
    EXPECT_NE(std::string(e.what()).find("--stand-height"), std::string::npos);
  }
}

// A wide, low crate on the table outweighs the bit and its stand, as the clutter of a real
// workshop can (the 640x480 clutter scan of tests/tools met it); the roof its silhouettes cannot
// carve rises to about 50 mm. With the stand's height given, the part kept is the one that
// reaches highest: the bit.
TEST(Isolate, AGivenStandHeightKeepsTheToolOverALargerLowCrate) {
  const StandScene& scene = stand_scene();
  const tt::ConvexSolid crate = tt::box_solid(Eigen::Vector3d(30, -60, -32), Eigen::Vector3d(60, 60, 0));
  const tmesh::CarvedHull hull = scene.carve({scene.bit, scene.stand, crate});
  tmesh::IsolationOptions given;
  given.stand_height_mm = kStandTop;
  const tmesh::IsolatedTool tool = tmesh::isolate_tool_head(hull, given);
  double top = 0.0;
  std::size_t on_crate = 0;
  for (const auto& p : tool.points) {
    top = std::max(top, height(p));
    if (p.x() > 25.0) ++on_crate;
  }
  std::size_t crate_points = 0;
  for (const auto& p : hull.points) crate_points += p.x() > 25.0 ? 1 : 0;
  std::printf("[ isolate  ] crate beside the stand: %zu hull points on it, %zu kept; kept top %.2f mm (bit top 110), %zu parts dropped\n",
              crate_points, on_crate, top, tool.components_dropped);
  EXPECT_GT(crate_points, 1000u);
  EXPECT_EQ(on_crate, 0u);
  EXPECT_GT(top, 109.0);
  EXPECT_GE(tool.components_dropped, 1u);
}

TEST(Isolate, AGivenStandHeightKeepsTheToolUnderALooseSpeckThatReachesHigher) {
  // A tooth tip the carving cut loose floats above the tool: it reaches higher, but stands on nothing.
  const StandScene& scene = stand_scene();
  const tt::ConvexSolid speck = tt::box_solid(Eigen::Vector3d(14, -2, -121), Eigen::Vector3d(18, 2, -117));
  const tmesh::CarvedHull hull = scene.carve({scene.bit, scene.stand, speck});
  tmesh::IsolationOptions given;
  given.stand_height_mm = kStandTop;
  const tmesh::IsolatedTool tool = tmesh::isolate_tool_head(hull, given);
  double top = 0.0;
  std::size_t on_bit = 0;
  for (const auto& p : tool.points) {
    top = std::max(top, height(p));
    if (radial(p) < kRadius + 1.0 && height(p) > kStandTop + 5.0) ++on_bit;
  }
  std::printf("[ isolate  ] loose speck above the bit: %zu points kept, %zu on the bit, kept top %.2f mm (bit top 110, speck 121)\n",
              tool.points.size(), on_bit, top);
  // The visual hull of exact silhouettes overshoots the bit's top by about 2 mm (see above); the
  // speck's bottom is at 117.
  EXPECT_GT(on_bit, 1000u);
  EXPECT_GT(top, 109.0);
  EXPECT_LT(top, 115.0);
}
