// Every BOP file the dataset writer produces carries bop_toolkit's fields with the right values.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "dataset_writer_fixtures.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/camera_io.hpp"

namespace ttool::render {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json read_json(const fs::path& path) { return json::parse(ttool::read_file(path)); }

struct Extent {
  long count = 0;
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
};
Extent extent_of(const std::vector<std::uint8_t>& mask) {
  Extent e;
  for (int y = 0; y < test::kFrameHeight; ++y) {
    for (int x = 0; x < test::kFrameWidth; ++x) {
      if (!mask[static_cast<std::size_t>(y) * test::kFrameWidth + x]) continue;
      ++e.count;
      e.x0 = std::min(e.x0, x);
      e.y0 = std::min(e.y0, y);
      e.x1 = std::max(e.x1, x);
      e.y1 = std::max(e.y1, y);
    }
  }
  return e;
}

class DatasetWriterBop : public ::testing::Test {
 protected:
  void SetUp() override {
    const fs::path dir = ttool::test::scratch_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    library_ = test::make_two_tool_library(dir / "library");
    out_ = dir / "out";
  }
  fs::path library_;
  fs::path out_;
};

TEST_F(DatasetWriterBop, SceneFilesCarryEveryFieldWithCorrectValues) {
  DatasetWriter writer(test::two_tool_info(out_, library_));
  const DatasetFrame frame = test::synthetic_frame(0, 2, false);
  writer.write_frame(frame);
  writer.write_frame(test::synthetic_frame(0, 0, false));
  writer.finalize();
  const fs::path scene = out_ / "bop" / "train_pbr" / "000000";

  // scene_gt.json: obj_id, cam_R_m2c orthonormal and row-major, cam_t_m2c in mm.
  const json gt = read_json(scene / "scene_gt.json");
  ASSERT_EQ(gt.size(), 2u);
  ASSERT_EQ(gt.at("2").size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const json& entry = gt["2"][k];
    EXPECT_EQ(entry.at("obj_id").get<int>(), frame.instances[k].obj_id);
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R(r, c) = entry.at("cam_R_m2c")[static_cast<std::size_t>(3 * r + c)].get<double>();
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_LT((R - frame.instances[k].camera_from_model.linear()).cwiseAbs().maxCoeff(), 1e-15);
    for (int i = 0; i < 3; ++i) {
      EXPECT_DOUBLE_EQ(entry.at("cam_t_m2c")[static_cast<std::size_t>(i)].get<double>(),
                       frame.instances[k].camera_from_model.translation()(i));
    }
  }
  EXPECT_DOUBLE_EQ(gt["2"][0]["cam_t_m2c"][2].get<double>(), 302.0);  // 300 mm + image_id

  // scene_camera.json: cam_K, the OpenCV cam_model, depth_scale, world-to-camera in mm.
  const json cam = read_json(scene / "scene_camera.json").at("2");
  const Camera camera = test::frame_camera();
  const std::vector<double> K = cam.at("cam_K").get<std::vector<double>>();
  EXPECT_EQ(K, (std::vector<double>{50.0, 0.0, 31.7, 0.0, 51.0, 23.4, 0.0, 0.0, 1.0}));
  EXPECT_EQ(cam.at("cam_model").at("projection_model_type"), "OPENCV");
  EXPECT_EQ(cam.at("cam_model").at("image_width"), test::kFrameWidth);
  EXPECT_DOUBLE_EQ(cam.at("depth_scale").get<double>(), 0.1);
  EXPECT_EQ(camera_from_bop_json(cam, "scene_camera.json"), camera);
  const Eigen::Isometry3d w2c = frame.world_from_camera.inverse();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(cam.at("cam_t_w2c")[static_cast<std::size_t>(i)].get<double>(), w2c.translation()(i), 1e-12);
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(cam.at("cam_R_w2c")[static_cast<std::size_t>(3 * i + j)].get<double>(), w2c.linear()(i, j), 1e-15);
    }
  }

  // scene_gt_info.json against the frame's own masks and the written depth.
  const fs::path depth_png = scene / "depth" / "000002.png";
  const auto units = test::read_single_channel<std::uint16_t>(depth_png, OIIO::TypeDesc::UINT16);
  const json info = read_json(scene / "scene_gt_info.json").at("2");
  ASSERT_EQ(info.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const std::uint16_t id = frame.instances[k].instance_id;
    const auto& full = frame.render.full_masks.at(id);
    const Extent all = extent_of(full);
    const Extent visible = extent_of(frame.render.visible_mask(id));
    long valid = 0;
    for (std::size_t i = 0; i < full.size(); ++i) valid += full[i] && units[i] > 0;
    const json& e = info[k];
    EXPECT_EQ(e.at("px_count_all").get<long>(), all.count);
    EXPECT_EQ(e.at("px_count_visib").get<long>(), visible.count);
    EXPECT_EQ(e.at("px_count_valid").get<long>(), valid);
    EXPECT_DOUBLE_EQ(e.at("visib_fract").get<double>(), static_cast<double>(visible.count) / all.count);
    EXPECT_EQ(e.at("bbox_obj").get<std::vector<int>>(), (std::vector<int>{all.x0, all.y0, all.x1 - all.x0, all.y1 - all.y0}));
    EXPECT_EQ(e.at("bbox_visib").get<std::vector<int>>(),
              (std::vector<int>{visible.x0, visible.y0, visible.x1 - visible.x0, visible.y1 - visible.y0}));
  }
  // The disk (r = 11 px, 377 px) is partly behind the bar; the bar is fully visible.
  EXPECT_EQ(info[0]["px_count_all"].get<long>(), 377);
  EXPECT_GT(info[0]["px_count_visib"].get<long>(), 200);
  EXPECT_LT(info[0]["visib_fract"].get<double>(), 0.9);
  EXPECT_DOUBLE_EQ(info[1]["visib_fract"].get<double>(), 1.0);
}

TEST_F(DatasetWriterBop, MasksDepthAndRgbFilesHoldTheFrame) {
  DatasetWriter writer(test::two_tool_info(out_, library_));
  const DatasetFrame frame = test::synthetic_frame(1, 4, true);
  writer.write_frame(frame);
  writer.finalize();
  const fs::path scene = out_ / "bop" / "val_pbr" / "000001";
  int w = 0, h = 0;
  const auto units = test::read_single_channel<std::uint16_t>(scene / "depth" / "000004.png", OIIO::TypeDesc::UINT16, &w, &h);
  ASSERT_EQ(w, test::kFrameWidth);
  ASSERT_EQ(h, test::kFrameHeight);
  double worst_depth_error = 0.0;
  for (std::size_t i = 0; i < units.size(); ++i) {
    worst_depth_error = std::max(worst_depth_error, std::abs(units[i] * 0.1 - frame.render.depth_z[i]));
  }
  EXPECT_LE(worst_depth_error, 0.05 + 1e-4);  // half a depth unit, plus float rounding

  std::vector<std::uint8_t> any_visible(units.size(), 0);
  for (std::size_t k = 0; k < frame.instances.size(); ++k) {
    const std::uint16_t id = frame.instances[k].instance_id;
    const std::string name = "000004_00000" + std::to_string(k) + ".png";
    const auto mask = test::read_single_channel<std::uint8_t>(scene / "mask" / name, OIIO::TypeDesc::UINT8);
    const auto visib = test::read_single_channel<std::uint8_t>(scene / "mask_visib" / name, OIIO::TypeDesc::UINT8);
    const auto& full = frame.render.full_masks.at(id);
    for (std::size_t i = 0; i < units.size(); ++i) {
      ASSERT_EQ(mask[i], full[i] ? 255 : 0) << name << " pixel " << i;
      ASSERT_EQ(visib[i], frame.render.instance_mask[i] == id ? 255 : 0) << name << " pixel " << i;
      // A visible or hidden silhouette pixel always has a surface in front: depth is known there.
      if (visib[i] || mask[i]) {
        ASSERT_GT(units[i], 0) << name << " pixel " << i;
      }
      if (visib[i]) any_visible[i] = 1;
    }
  }
  // Where the depth sees no labelled tool it sees the floor or nothing; the floor rows only.
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      if (!any_visible[i]) {
        EXPECT_EQ(units[i] > 0, y >= 34) << x << "," << y;
      }
    }
  }

  auto in = OIIO::ImageInput::open((scene / "rgb" / "000004.png").string());
  ASSERT_TRUE(in);
  std::vector<std::uint8_t> rgb(frame.rgb8.size());
  ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, rgb.data()));
  EXPECT_EQ(rgb, frame.rgb8);
}

TEST_F(DatasetWriterBop, CameraAndModelsDescribeTheDatasetInMillimetres) {
  DatasetInfo info = test::two_tool_info(out_, library_);
  info.camera = test::frame_camera();
  DatasetWriter writer(info);
  const json camera = read_json(out_ / "bop" / "camera.json");
  EXPECT_DOUBLE_EQ(camera.at("fx").get<double>(), 50.0);
  EXPECT_DOUBLE_EQ(camera.at("fy").get<double>(), 51.0);
  EXPECT_DOUBLE_EQ(camera.at("cx").get<double>(), 31.7);
  EXPECT_DOUBLE_EQ(camera.at("cy").get<double>(), 23.4);
  EXPECT_EQ(camera.at("width").get<int>(), test::kFrameWidth);
  EXPECT_EQ(camera.at("height").get<int>(), test::kFrameHeight);
  EXPECT_DOUBLE_EQ(camera.at("depth_scale").get<double>(), 0.1);
  EXPECT_EQ(camera.at("cam_model").at("projection_params").size(), 8u);  // fx fy cx cy k1 k2 p1 p2

  const json models = read_json(out_ / "bop" / "models" / "models_info.json");
  ASSERT_EQ(models.size(), 2u);
  // Ø20 × 120 cylinder: the farthest vertices are opposite rim points at the two ends.
  const json& auger = models.at("1");
  EXPECT_NEAR(auger.at("diameter").get<double>(), std::hypot(20.0, 120.0), 1e-4);
  EXPECT_NEAR(auger.at("min_x").get<double>(), -10.0, 1e-5);
  EXPECT_NEAR(auger.at("min_z").get<double>(), 0.0, 1e-5);
  EXPECT_NEAR(auger.at("size_x").get<double>(), 20.0, 1e-5);
  EXPECT_NEAR(auger.at("size_z").get<double>(), 120.0, 1e-5);
  EXPECT_NEAR(models.at("2").at("diameter").get<double>(), std::hypot(8.0, 90.0), 1e-4);

  // The PLY: bop_toolkit's header, as many vertices and faces as the library model.
  const std::string ply = ttool::read_file(out_ / "bop" / "models" / "obj_000001.ply");
  const auto mesh = ttool::test::cylinder_mesh(10.0, 120.0, 24, 3);
  EXPECT_EQ(ply.rfind("ply\nformat ascii 1.0\n", 0), 0u);
  EXPECT_NE(ply.find("element vertex " + std::to_string(mesh.vertices.size()) + "\n"), std::string::npos);
  EXPECT_NE(ply.find("element face " + std::to_string(mesh.faces.size()) + "\n"), std::string::npos);
  EXPECT_NE(ply.find("property list uchar int vertex_indices\nend_header\n"), std::string::npos);
  std::istringstream body(ply.substr(ply.find("end_header\n") + 11));
  double max_normal_error = 0.0, max_radius_error = 0.0;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    double x, y, z, nx, ny, nz;
    body >> x >> y >> z >> nx >> ny >> nz;
    max_normal_error = std::max(max_normal_error, std::abs(std::sqrt(nx * nx + ny * ny + nz * nz) - 1.0));
    if (z > 1e-3 && z < 120.0 - 1e-3) max_radius_error = std::max(max_radius_error, std::abs(std::hypot(x, y) - 10.0));
  }
  EXPECT_LT(max_normal_error, 2e-6);
  EXPECT_LT(max_radius_error, 2e-5);
  int corners = 0, a = 0;
  body >> corners >> a;
  EXPECT_EQ(corners, 3);
}

TEST_F(DatasetWriterBop, CameraJsonComesFromTheFirstFrameWhenNotGiven) {
  DatasetWriter writer(test::two_tool_info(out_, library_));
  EXPECT_FALSE(fs::exists(out_ / "bop" / "camera.json"));
  writer.write_frame(test::synthetic_frame(2, 1, false));
  writer.finalize();
  const json camera = read_json(out_ / "bop" / "camera.json");
  EXPECT_DOUBLE_EQ(camera.at("fx").get<double>(), 50.0);
  EXPECT_EQ(camera.at("cam_model").at("projection_model_type"), "OPENCV");
}

}  // namespace
}  // namespace ttool::render
