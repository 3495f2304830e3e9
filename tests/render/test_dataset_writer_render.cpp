// A tiny real render through the dataset writer: the written masks agree with the written depth.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "dataset_writer_fixtures.hpp"
#include "render_fixtures.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/render/image_output.hpp"
#include "ttool/render/render.hpp"

namespace ttool::render {
namespace {

namespace fs = std::filesystem;

TEST(DatasetWriterRender, WrittenMasksAgreeWithWrittenDepth) {
  const fs::path dir = ttool::test::scratch_dir("DatasetWriterRender");
  const fs::path library = test::make_two_tool_library(dir / "library");
  Scene scene = test::empty_scene(0.5f);
  // A bit (tool 1) seen from the side, a thinner bit (tool 2) crossing in front of it.
  SceneObject bit = test::object_at(make_cylinder(10.0, 120.0, 32), {-60.0, 0.0, 260.0}, Conductor::steel(0.3f, 0.5f), 1);
  bit.world_from_model.rotate(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));
  SceneObject thin = test::object_at(make_cylinder(4.0, 90.0, 24), {0.0, -45.0, 200.0}, Conductor::chrome(0.1f, 0.0f), 2);
  thin.world_from_model.rotate(Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()));
  scene.objects = {bit, thin};
  RenderOptions options;
  options.samples_per_pixel = 2;
  options.full_object_masks = true;
  const Camera camera = test::small_pinhole(96, 72);

  DatasetFrame frame;
  frame.scene_id = 5;
  frame.image_id = 0;
  frame.camera = camera;
  frame.render = render_image(scene, camera, 11, options);
  frame.rgb8 = to_srgb8(frame.render);
  for (const SceneObject& object : scene.objects) {
    FrameInstance instance;
    instance.obj_id = object.instance_id;
    instance.tool_id = object.instance_id == 1 ? "auger_drill_bit_20_120" : "twist_drill_bit_8_90";
    instance.instance_id = object.instance_id;
    instance.camera_from_model = object.world_from_model;  // camera at the world origin
    frame.instances.push_back(instance);
  }
  DatasetInfo info = test::two_tool_info(dir / "out", library);
  DatasetWriter writer(info);
  writer.write_frame(frame);
  writer.finalize();

  const fs::path scene_dir = dir / "out" / "bop" / "train_pbr" / "000005";
  const auto depth = test::read_single_channel<std::uint16_t>(scene_dir / "depth" / "000000.png", OIIO::TypeDesc::UINT16);
  std::vector<int> visible_owner(depth.size(), 0);
  long visible_pixels = 0, hidden_pixels = 0;
  for (int k = 0; k < 2; ++k) {
    const std::string name = "000000_00000" + std::to_string(k) + ".png";
    const auto visib = test::read_single_channel<std::uint8_t>(scene_dir / "mask_visib" / name, OIIO::TypeDesc::UINT8);
    const auto full = test::read_single_channel<std::uint8_t>(scene_dir / "mask" / name, OIIO::TypeDesc::UINT8);
    for (std::size_t i = 0; i < depth.size(); ++i) {
      if (visib[i]) {
        EXPECT_EQ(visible_owner[i], 0) << "two visible masks share pixel " << i;
        visible_owner[i] = k + 1;
        EXPECT_TRUE(full[i]) << "visible but outside the silhouette at " << i;
        ++visible_pixels;
      } else if (full[i]) {
        ++hidden_pixels;
      }
    }
  }
  // Only labelled tools stand in front of the environment: depth is known exactly where a
  // visible mask is set.
  for (std::size_t i = 0; i < depth.size(); ++i) EXPECT_EQ(depth[i] > 0, visible_owner[i] > 0) << i;
  EXPECT_GT(visible_pixels, 300);  // about 265 px of the thick bit and 135 px of the thin one
  EXPECT_GT(hidden_pixels, 10);  // the thin bit hides part of the thick one

  const auto info_json = nlohmann::json::parse(ttool::read_file(scene_dir / "scene_gt_info.json")).at("0");
  EXPECT_LT(info_json[0].at("visib_fract").get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(info_json[1].at("visib_fract").get<double>(), 1.0);
  EXPECT_EQ(info_json[0].at("px_count_valid"), info_json[0].at("px_count_all"));
}

}  // namespace
}  // namespace ttool::render
