// Dense point clouds (PLY) merged into an isolated tool: read in both encodings, cropped to the
// tool's region above the stand cut, with normals estimated where the file has none.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "test_data.hpp"
#include "ttool/core/error.hpp"
#include "ttool/mesh/point_cloud_fusion.hpp"

namespace tmesh = ttool::mesh;

namespace {

// Points on a Ø10 cylinder about the z axis from height 0 to 100 (z = -height), then clutter:
// a ring at radius 20 and a patch of the board (z = 0).
std::vector<Eigen::Vector3d> cloud_points(std::size_t& on_tool_above_40) {
  std::vector<Eigen::Vector3d> points;
  on_tool_above_40 = 0;
  for (int h = 0; h <= 100; ++h) {
    for (int a = 0; a < 36; ++a) {
      const double angle = 2.0 * M_PI * a / 36.0;
      points.emplace_back(5.0 * std::cos(angle), 5.0 * std::sin(angle), -static_cast<double>(h));
      if (h >= 40) ++on_tool_above_40;  // the cut keeps heights >= 40
    }
  }
  for (int a = 0; a < 100; ++a) points.emplace_back(20.0 * std::cos(a * 0.0628), 20.0 * std::sin(a * 0.0628), -60.0);
  for (int i = 0; i < 100; ++i) points.emplace_back(-20.0 + 0.4 * i, 8.0, 0.0);
  return points;
}

// The region a carve and isolation would give: cells within radius 6 of the axis, heights 40…105.
tmesh::IsolatedTool rod_tool() {
  tmesh::IsolatedTool tool;
  tool.stand_found = true;
  tool.stand_top_height_mm = 40.0;
  tmesh::OccupancyGrid& g = tool.region;
  g.origin_mm = Eigen::Vector3d(-30, -30, -110);
  g.cell_mm = 1.0;
  g.size = Eigen::Vector3i(60, 60, 111);
  g.occupied.assign(static_cast<std::size_t>(g.size.prod()), 0);
  for (int k = 0; k < g.size.z(); ++k)
    for (int j = 0; j < g.size.y(); ++j)
      for (int i = 0; i < g.size.x(); ++i) {
        const Eigen::Vector3d c = g.centre(i, j, k);
        if (std::hypot(c.x(), c.y()) < 6.0 && -c.z() > 40.0 && -c.z() < 105.0) g.occupied[g.index(i, j, k)] = 1;
      }
  for (int h = 41; h <= 105; h += 2) {
    for (int a = 0; a < 24; ++a) {
      const Eigen::Vector3d n(std::cos(a * M_PI / 12), std::sin(a * M_PI / 12), 0.0);
      tool.points.push_back(5.2 * n + Eigen::Vector3d(0, 0, -h));
      tool.normals.push_back(n);
    }
  }
  return tool;
}

void write_ascii(const std::filesystem::path& file, const std::vector<Eigen::Vector3d>& points) {
  std::ofstream out(file);
  out << "ply\nformat ascii 1.0\ncomment test cloud\nelement vertex " << points.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nelement face 0\n"
         "property list uchar int vertex_indices\nend_header\n";
  for (const auto& p : points) out << p.x() << " " << p.y() << " " << p.z() << " 200\n";
}

// Binary little-endian in metres, double coordinates, float normals, a colour byte in between.
void write_binary(const std::filesystem::path& file, const std::vector<Eigen::Vector3d>& points, std::size_t keep_bytes = ~std::size_t{0}) {
  std::string body;
  for (const auto& p : points) {
    const double xyz[3] = {p.x() / 1000.0, p.y() / 1000.0, p.z() / 1000.0};
    body.append(reinterpret_cast<const char*>(xyz), sizeof(xyz));
    body.push_back(static_cast<char>(128));
    const Eigen::Vector2d radial = p.head<2>().normalized();
    const float n[3] = {static_cast<float>(radial.x()), static_cast<float>(radial.y()), 0.0f};
    body.append(reinterpret_cast<const char*>(n), sizeof(n));
  }
  std::ofstream out(file, std::ios::binary);
  out << "ply\nformat binary_little_endian 1.0\nelement vertex " << points.size()
      << "\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\n"
         "property float nx\nproperty float ny\nproperty float nz\nend_header\n";
  out.write(body.data(), static_cast<std::streamsize>(std::min(keep_bytes, body.size())));
}

}  // namespace

TEST(PointCloudFusion, ReadsAsciiAndBinaryPlyInMillimetres) {
  const auto dir = ttool::test::scratch_dir("fusion_read");
  std::size_t unused = 0;
  const auto points = cloud_points(unused);
  write_ascii(dir / "a.ply", points);
  write_binary(dir / "b.ply", points);
  const tmesh::PointCloud a = tmesh::read_point_cloud_ply(dir / "a.ply");
  const tmesh::PointCloud b = tmesh::read_point_cloud_ply(dir / "b.ply", 1000.0);
  ASSERT_EQ(a.points.size(), points.size());
  ASSERT_EQ(b.points.size(), points.size());
  EXPECT_TRUE(a.normals.empty());
  ASSERT_EQ(b.normals.size(), points.size());
  double worst_a = 0.0;
  double worst_b = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    worst_a = std::max(worst_a, (a.points[i] - points[i]).norm());
    worst_b = std::max(worst_b, (b.points[i] - points[i]).norm());
  }
  EXPECT_LT(worst_a, 1e-4);  // float text
  EXPECT_LT(worst_b, 1e-9);  // doubles, scaled from metres
  EXPECT_NEAR(b.normals[5].norm(), 1.0, 1e-6);
}

TEST(PointCloudFusion, RejectsTruncatedAndBigEndianFiles) {
  const auto dir = ttool::test::scratch_dir("fusion_bad");
  std::size_t unused = 0;
  const auto points = cloud_points(unused);
  write_binary(dir / "short.ply", points, 1000);
  try {
    tmesh::read_point_cloud_ply(dir / "short.ply");
    ADD_FAILURE() << "a truncated file was accepted";
  } catch (const ttool::Error& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "big.ply") << "ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty float x\nend_header\n";
  EXPECT_THROW(tmesh::read_point_cloud_ply(dir / "big.ply"), ttool::Error);
  EXPECT_THROW(tmesh::read_point_cloud_ply(dir / "missing.ply"), ttool::Error);
}

TEST(PointCloudFusion, KeepsOnlyTheToolAboveTheCutWithOutwardNormals) {
  std::size_t expected = 0;
  const auto points = cloud_points(expected);
  const tmesh::IsolatedTool tool = rod_tool();
  tmesh::PointCloud cloud;
  cloud.points = points;
  tmesh::FusionStats stats;
  const tmesh::IsolatedTool fused = tmesh::fuse_point_cloud(tool, cloud, tmesh::FusionOptions{}, &stats);
  std::printf("[ fusion   ] %zu cloud points, %zu merged (%zu on the rod above the cut), %zu normals estimated\n",
              stats.cloud_points, stats.kept, expected, stats.normals_estimated);
  EXPECT_EQ(stats.kept, expected);
  ASSERT_EQ(fused.points.size(), tool.points.size() + expected);
  std::size_t outward = 0;
  for (std::size_t i = tool.points.size(); i < fused.points.size(); ++i) {
    const Eigen::Vector3d& p = fused.points[i];
    EXPECT_GE(-p.z(), 40.0);
    EXPECT_NEAR(std::hypot(p.x(), p.y()), 5.0, 1e-9);
    const Eigen::Vector3d radial(p.x(), p.y(), 0.0);
    if (fused.normals[i].dot(radial.normalized()) > 0.95) ++outward;
  }
  EXPECT_EQ(outward, expected);
  // A cloud in another frame: shifted by 100 mm, moved back through world_from_cloud.
  tmesh::PointCloud shifted = cloud;
  for (auto& p : shifted.points) p.x() += 100.0;
  tmesh::FusionOptions moved;
  moved.world_from_cloud = Eigen::Translation3d(-100.0, 0.0, 0.0) * Eigen::Isometry3d::Identity();
  EXPECT_EQ(tmesh::fuse_point_cloud(tool, shifted, moved).points.size(), fused.points.size());
}
