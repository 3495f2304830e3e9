// The plate press on the lens a visual hull leaves of a disc: two spherical caps meeting at the
// disc's rim, around a tilted mid-plane, thick in the middle and thin at the rim.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "ttool/core/error.hpp"
#include "ttool/mesh/plate.hpp"

namespace {

struct Lens {
  Eigen::Vector3d centre{40, -10, -70};
  Eigen::Vector3d normal = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 0).normalized()) * Eigen::Vector3d::UnitX();
  double radius = 50.0;       // the disc's rim
  double half_thick = 9.0;    // the lens's half thickness at the centre
  // Height of the lens surface above the mid-plane at distance r from the axis (a spherical cap).
  double cap(double r) const {
    const double R = (radius * radius + half_thick * half_thick) / (2.0 * half_thick);
    return std::sqrt(std::max(0.0, R * R - r * r)) - (R - half_thick);
  }
};

ttool::mesh::IsolatedTool lens_tool(const Lens& lens) {
  ttool::mesh::IsolatedTool tool;
  auto& g = tool.region;
  g.cell_mm = 1.0;
  g.origin_mm = lens.centre - Eigen::Vector3d::Constant(60);
  g.size = Eigen::Vector3i::Constant(120);
  g.occupied.assign(static_cast<std::size_t>(g.size.prod()), 0);
  const Eigen::Vector3d u = lens.normal.unitOrthogonal(), v = lens.normal.cross(u);
  for (int k = 0; k < g.size.z(); ++k)
    for (int j = 0; j < g.size.y(); ++j)
      for (int i = 0; i < g.size.x(); ++i) {
        const Eigen::Vector3d d = g.centre(i, j, k) - lens.centre;
        const double h = d.dot(lens.normal), r = std::hypot(d.dot(u), d.dot(v));
        if (r < lens.radius && std::abs(h) <= lens.cap(r)) g.occupied[g.index(i, j, k)] = 1;
      }
  // Surface points on both caps, about 0.5 mm apart.
  for (double r = 0.25; r < lens.radius; r += 0.5) {
    const int around = std::max(8, static_cast<int>(2 * M_PI * r / 0.5));
    for (int a = 0; a < around; ++a) {
      const double phi = 2 * M_PI * a / around;
      const Eigen::Vector3d in_plane = r * (std::cos(phi) * u + std::sin(phi) * v);
      for (double side : {1.0, -1.0}) {
        tool.points.push_back(lens.centre + in_plane + side * lens.cap(r) * lens.normal);
        tool.normals.push_back(side * lens.normal);
      }
    }
  }
  return tool;
}

TEST(PlatePress, FindsTheLensMidPlaneAndPressesItToTheGivenThickness) {
  const Lens lens;
  ttool::mesh::IsolatedTool tool = lens_tool(lens);
  const std::size_t points = tool.points.size();
  std::size_t inside = 0;  // within the slab before: the rim, where the lens is thinner than the blade
  for (const auto& p : tool.points) inside += std::abs((p - lens.centre).dot(lens.normal)) <= 0.7;
  const ttool::mesh::PlateFit fit = ttool::mesh::press_into_plate(tool, 1.4);
  EXPECT_LT(std::acos(std::min(1.0, std::abs(fit.normal.dot(lens.normal)))) * 180 / M_PI, 0.5);
  EXPECT_LT(std::abs((fit.centre_mm - lens.centre).dot(lens.normal)), 0.2) << "mid-plane offset, mm";
  EXPECT_NEAR(fit.hull_thickness_mm, 2 * lens.half_thick, 1.5);
  EXPECT_EQ(tool.points.size(), points);
  double worst = 0.0;
  for (std::size_t i = 0; i < tool.points.size(); ++i) {
    const double h = (tool.points[i] - lens.centre).dot(lens.normal);
    worst = std::max(worst, std::abs(h));
    EXPECT_GT(tool.normals[i].dot(h >= 0 ? lens.normal : -lens.normal), 0.99) << "pressed normals point outward";
  }
  EXPECT_LT(worst, 0.7 + 0.2) << "every point within the 1.4 mm slab (plus the plane's error)";
  // Only the rim keeps its points; the fitted plane is a little off the true one, so the counts
  // agree to 1 %.
  EXPECT_NEAR(static_cast<double>(fit.points_pressed + inside), static_cast<double>(points), 0.01 * points);
  EXPECT_LT(static_cast<double>(inside), 0.1 * static_cast<double>(points));
}

TEST(PlatePress, DropsLensPointsBeyondTheOutline) {
  const Lens lens;
  ttool::mesh::IsolatedTool tool = lens_tool(lens);
  const std::size_t points = tool.points.size();
  // Off the plane a hull can reach past the rim where no photo saw it edge-on: 5 mm up, 58 mm out.
  const Eigen::Vector3d u = lens.normal.unitOrthogonal();
  for (int k = 0; k < 50; ++k) {
    tool.points.push_back(lens.centre + 5.0 * lens.normal + (58.0 + 0.1 * k) * u);
    tool.normals.push_back(lens.normal);
  }
  const ttool::mesh::PlateFit fit = ttool::mesh::press_into_plate(tool, 1.4);
  EXPECT_EQ(fit.points_dropped, 50u);
  EXPECT_EQ(tool.points.size(), points);
  EXPECT_EQ(tool.normals.size(), points);
  double widest = 0.0;
  for (const auto& p : tool.points) {
    const Eigen::Vector3d d = p - lens.centre;
    widest = std::max(widest, (d - d.dot(lens.normal) * lens.normal).norm());
  }
  EXPECT_LT(widest, lens.radius + 0.01);
}

TEST(PlatePress, RefusesAThicknessThatIsNotOne) {
  ttool::mesh::IsolatedTool tool = lens_tool(Lens{});
  EXPECT_THROW(ttool::mesh::press_into_plate(tool, 0.0), ttool::Error);
  EXPECT_THROW(ttool::mesh::press_into_plate(tool, std::nan("")), ttool::Error);
}

// A spade bit as carved: a round Ø8 shank up to 40 mm, then a paddle 25 mm wide whose carved
// section is a lens 5.6 mm thick in the middle (the hull of a 2.5 mm paddle), up to 80 mm.
struct CarvedSpade {
  double shank_radius = 4.0, shank_top = 40.0, top = 80.0;
  double half_width = 12.5, half_thick = 2.8;
  double lens(double x) const { return half_thick * (1.0 - (x * x) / (half_width * half_width)); }
};

ttool::mesh::IsolatedTool carved_spade(const CarvedSpade& b) {
  ttool::mesh::IsolatedTool tool;
  tool.up = Eigen::Vector3d::UnitZ();
  auto& g = tool.region;
  g.cell_mm = 0.5;
  g.origin_mm = Eigen::Vector3d(-15, -15, 0);
  g.size = Eigen::Vector3i(60, 60, 162);
  g.occupied.assign(static_cast<std::size_t>(g.size.prod()), 0);
  for (int k = 0; k < g.size.z(); ++k)
    for (int j = 0; j < g.size.y(); ++j)
      for (int i = 0; i < g.size.x(); ++i) {
        const Eigen::Vector3d c = g.centre(i, j, k);
        if (c.z() > b.top) continue;
        const bool in = c.z() <= b.shank_top ? std::hypot(c.x(), c.y()) <= b.shank_radius
                                             : std::abs(c.x()) < b.half_width && std::abs(c.y()) <= b.lens(c.x());
        if (in) g.occupied[g.index(i, j, k)] = 1;
      }
  for (double z = 0.25; z < b.shank_top; z += 0.5)
    for (int a = 0; a < 50; ++a) {
      const Eigen::Vector3d radial(std::cos(2 * M_PI * a / 50), std::sin(2 * M_PI * a / 50), 0);
      tool.points.push_back(b.shank_radius * radial + Eigen::Vector3d(0, 0, z));
      tool.normals.push_back(radial);
    }
  for (double z = b.shank_top + 0.25; z < b.top; z += 0.5)
    for (double x = -b.half_width + 0.25; x < b.half_width; x += 0.5)
      for (double side : {1.0, -1.0}) {
        tool.points.emplace_back(x, side * b.lens(x), z);
        tool.normals.emplace_back(0, side, 0);
      }
  return tool;
}

TEST(PlatePress, PressesASpadesPaddleAndLeavesItsRoundShank) {
  const CarvedSpade spade;
  ttool::mesh::IsolatedTool tool = carved_spade(spade);
  const ttool::mesh::PlateFit fit = ttool::mesh::press_into_plate(tool, 2.5);
  EXPECT_GT(std::abs(fit.normal.y()), 0.999) << "the paddle's normal";
  EXPECT_NEAR(fit.flat_height_mm, spade.top - spade.shank_top, 2.0) << "only the paddle's heights are flat";
  double paddle_worst = 0.0, shank_radius_low = 1e9, shank_radius_high = 0.0;
  for (const auto& p : tool.points) {
    if (p.z() > spade.shank_top + 1.0) paddle_worst = std::max(paddle_worst, std::abs(p.y()));
    if (p.z() < spade.shank_top - 1.0) {
      shank_radius_low = std::min(shank_radius_low, std::hypot(p.x(), p.y()));
      shank_radius_high = std::max(shank_radius_high, std::hypot(p.x(), p.y()));
    }
  }
  EXPECT_LT(paddle_worst, 1.25 + 0.05) << "the paddle within the 2.5 mm slab";
  EXPECT_NEAR(shank_radius_low, spade.shank_radius, 1e-9) << "the shank is not pressed";
  EXPECT_NEAR(shank_radius_high, spade.shank_radius, 1e-9);
}

TEST(PlatePress, PressesAToolFlatOverMostOfItsHeightWhole) {
  // A blade's slabs just above the stand also hold the stand's corners: not flat, pressed anyway.
  CarvedSpade blade;
  blade.shank_top = 8.0;
  blade.shank_radius = 6.0;
  ttool::mesh::IsolatedTool tool = carved_spade(blade);
  // A cap at the cut, below the lowest cells' centres (0.25 mm).
  for (double x = -5.0; x <= 5.0; x += 0.5) {
    tool.points.emplace_back(x, 3.0, 0.1);
    tool.normals.emplace_back(0, 0, -1);
  }
  const ttool::mesh::PlateFit fit = ttool::mesh::press_into_plate(tool, 2.5);
  EXPECT_NEAR(fit.flat_height_mm, blade.top, 1.0);
  EXPECT_EQ(fit.points_dropped, 0u);
  double worst = 0.0;
  for (const auto& p : tool.points) worst = std::max(worst, std::abs(p.y()));
  EXPECT_LT(worst, 1.25 + 0.05) << "every point, the block's and the cap's too, within the slab";
}

TEST(PlatePress, RefusesAToolWithNoFlatPart) {
  CarvedSpade round;
  round.shank_top = round.top;  // a shank alone
  ttool::mesh::IsolatedTool tool = carved_spade(round);
  EXPECT_THROW(ttool::mesh::press_into_plate(tool, 2.5), ttool::Error);
}

}  // namespace
