// The disc clip on what the carving and the roof trim leave of a saw blade standing in a slotted
// stand: a toothed plate cut by the stand's chord, its teeth blunted unevenly (as the masks round
// them), and beside it, from the cut to the roof's top, the trim's extrusion of the blade's section
// at the roof's top: square corners outside the blade.
#include <gtest/gtest.h>

#include <cmath>

#include "ttool/mesh/plate.hpp"

namespace {

constexpr double kTip = 50.0, kGullet = 45.0, kHalfThick = 0.7;
const Eigen::Vector3d kCentre(10.0, 20.0, -60.0);  // board frame: the blade stands 60 mm above the board
constexpr double kCut = 30.0, kRoofTop = 45.0;     // heights above the board

// The blade plane is y-z (normal x); in-plane coordinates (y, height above the centre).
double tip_radius(int tooth) { return kTip - 1.5 * (1.0 + std::sin(2.3 * tooth)); }  // 0 to 3 mm blunted
double outline_radius(double phi) {
  const double teeth = phi / (2 * M_PI) * 24.0;
  const int tooth = static_cast<int>(std::floor(teeth));
  return kGullet + (tip_radius(tooth) - kGullet) * (teeth - tooth);  // a sawtooth: rake face, then the back
}

struct BladeScan {
  ttool::mesh::IsolatedTool tool;
  std::vector<bool> blade;  // per point: on the blade itself (not the extrusion)
};

BladeScan blade_scan() {
  BladeScan s;
  auto& tool = s.tool;
  tool.up = Eigen::Vector3d(0, 0, -1);
  tool.stand_top_height_mm = kCut;
  tool.roof_trim_top_height_mm = kRoofTop;
  auto add = [&](double y, double h, double x, bool on_blade) {
    tool.points.emplace_back(kCentre.x() + x, kCentre.y() + y, kCentre.z() - h);
    tool.normals.emplace_back(x >= 0 ? 1 : -1, 0, 0);
    s.blade.push_back(on_blade);
  };
  const double centre_height = -kCentre.z();
  // The section at the roof's top, which the trim extrudes down to the cut.
  const double roof_half_width = std::sqrt(kGullet * kGullet - std::pow(kRoofTop - centre_height, 2));
  for (double y = -kTip; y <= kTip; y += 0.5) {
    for (double h = -kTip; h <= kTip; h += 0.5) {
      const double height = centre_height + h;
      if (height < kCut) continue;
      const double phi = std::atan2(h, y) + M_PI;
      const bool inside = std::hypot(y, h) <= outline_radius(phi);
      const bool extruded = height <= kRoofTop && std::abs(y) <= roof_half_width;
      if (!inside && !extruded) continue;
      add(y, h, kHalfThick, inside);
      add(y, h, -kHalfThick, inside);
    }
  }
  // The extrusion's corners reach beyond the tip circle: square them off as the trim does.
  for (double height = kCut; height <= kRoofTop; height += 0.5) {
    for (double y = roof_half_width; y <= roof_half_width + 6.0; y += 0.5) {
      for (const double side : {1.0, -1.0}) {
        const double h = height - centre_height;
        if (std::hypot(y, h) <= outline_radius(std::atan2(h, side * y) + M_PI)) continue;
        add(side * y, h, kHalfThick, false);
        add(side * y, h, -kHalfThick, false);
      }
    }
  }
  auto& g = tool.region;
  g.cell_mm = 1.0;
  g.origin_mm = kCentre - Eigen::Vector3d(0.0, 60.0, 60.0);  // a cell layer centred on the mid-plane
  g.size = Eigen::Vector3i(1, 121, 121);
  g.occupied.assign(static_cast<std::size_t>(g.size.prod()), 0);
  for (const auto& p : tool.points) {
    const Eigen::Vector3i c = g.cell_of(p);
    if (c.x() >= 0 && c.y() >= 0 && c.z() >= 0 && c.x() < g.size.x() && c.y() < g.size.y() && c.z() < g.size.z())
      g.occupied[g.index(c.x(), c.y(), c.z())] = 1;
  }
  return s;
}

double in_plane_radius(const Eigen::Vector3d& p, const Eigen::Vector3d& centre) {
  return std::hypot(p.y() - centre.y(), p.z() - centre.z());
}

}  // namespace

TEST(DiscClip, DropsTheStandsCornersBesideTheBladeAndKeepsEveryTooth) {
  BladeScan s = blade_scan();
  double farthest_before = 0.0, outermost_tip = 0.0;
  std::size_t beyond = 0;
  for (int t = 0; t < 24; ++t) outermost_tip = std::max(outermost_tip, tip_radius(t));
  for (std::size_t i = 0; i < s.tool.points.size(); ++i) {
    farthest_before = std::max(farthest_before, in_plane_radius(s.tool.points[i], kCentre));
    beyond += in_plane_radius(s.tool.points[i], kCentre) > outermost_tip + 0.5;
  }
  ASSERT_GT(farthest_before, kTip + 2.0) << "the corners must reach beyond the teeth";
  ASSERT_GT(beyond, 100u);
  std::vector<Eigen::Vector3d> blade_points;
  for (std::size_t i = 0; i < s.tool.points.size(); ++i)
    if (s.blade[i]) blade_points.push_back(s.tool.points[i]);

  const auto clip = ttool::mesh::clip_to_tooth_circle(s.tool);
  ASSERT_TRUE(clip.has_value());
  EXPECT_LT(std::hypot(clip->centre_mm.y() - kCentre.y(), clip->centre_mm.z() - kCentre.z()), 0.5) << "centre, mm";
  EXPECT_NEAR(clip->tip_radius_mm, kTip - 1.5, 1.5) << "median of tips blunted by 0 to 3 mm";
  EXPECT_GE(clip->points_dropped, beyond);
  // Every point of the blade itself is kept, the outermost tooth included.
  std::size_t blade_kept = 0;
  double farthest_after = 0.0;
  for (const auto& p : s.tool.points) {
    farthest_after = std::max(farthest_after, in_plane_radius(p, kCentre));
    for (const auto& b : blade_points) {
      if ((p - b).squaredNorm() == 0.0) {
        ++blade_kept;
        break;
      }
    }
  }
  EXPECT_EQ(blade_kept, blade_points.size());
  EXPECT_LT(farthest_after, outermost_tip + 0.6);
}

TEST(DiscClip, FindsNoCircleWithoutPointsAboveTheRoof) {
  BladeScan s = blade_scan();
  s.tool.roof_trim_top_height_mm = 1000.0;  // everything is in the roof zone
  const std::size_t points = s.tool.points.size();
  EXPECT_FALSE(ttool::mesh::clip_to_tooth_circle(s.tool).has_value());
  EXPECT_EQ(s.tool.points.size(), points);
}

TEST(DiscClip, KeepsWhatReachesBeyondTheCircleAboveTheRoof) {
  // A tooth at the top that the fit leaves out (4 mm beyond the others, as when the masks bit the
  // rest of the rim): above the roof zone the outline is the silhouettes', so it stays.
  BladeScan s = blade_scan();
  std::vector<Eigen::Vector3d> spike;
  for (double r = kTip - 2.0; r <= kTip + 4.0; r += 0.25)
    for (double y = -0.5; y <= 0.5; y += 0.25)
      for (const double x : {kHalfThick, -kHalfThick}) spike.emplace_back(kCentre.x() + x, kCentre.y() + y, kCentre.z() - r);
  for (const auto& p : spike) {
    s.tool.points.push_back(p);
    s.tool.normals.emplace_back(p.x() > kCentre.x() ? 1 : -1, 0, 0);
  }
  const auto clip = ttool::mesh::clip_to_tooth_circle(s.tool);
  ASSERT_TRUE(clip.has_value());
  std::size_t spike_kept = 0;
  double corner = 0.0;
  for (const auto& p : s.tool.points) {
    for (const auto& q : spike) spike_kept += (p - q).squaredNorm() == 0.0;
    if (-p.z() <= kRoofTop) corner = std::max(corner, in_plane_radius(p, kCentre));
  }
  EXPECT_EQ(spike_kept, spike.size());
  EXPECT_LT(corner, kTip + 4.0 + 0.3) << "the roof zone's corners are still clipped, mm from the axis";
}
