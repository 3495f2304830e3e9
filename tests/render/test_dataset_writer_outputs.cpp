// ImageFolder, COCO, labels.txt and the mosaic, and the writer's refusals.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "dataset_writer_fixtures.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"

namespace ttool::render {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string error_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const ttool::Error& e) {
    return e.what();
  }
  return "";
}

// Decodes COCO's uncompressed column-major RLE.
std::vector<std::uint8_t> decode_rle(const json& rle) {
  const int h = rle.at("size")[0].get<int>();
  const int w = rle.at("size")[1].get<int>();
  std::vector<std::uint8_t> column_major;
  std::uint8_t value = 0;
  for (const auto& count : rle.at("counts")) {
    column_major.insert(column_major.end(), count.get<std::size_t>(), value);
    value ^= 1;
  }
  EXPECT_EQ(column_major.size(), static_cast<std::size_t>(w) * h);
  std::vector<std::uint8_t> mask(column_major.size());
  for (int x = 0; x < w; ++x)
    for (int y = 0; y < h; ++y) mask[static_cast<std::size_t>(y) * w + x] = column_major[static_cast<std::size_t>(x) * h + y];
  return mask;
}

class DatasetWriterOutputs : public ::testing::Test {
 protected:
  void SetUp() override {
    const fs::path dir = ttool::test::scratch_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    library_ = test::make_two_tool_library(dir / "library");
    out_ = dir / "out";
  }
  void write_all() {
    DatasetWriter writer(test::two_tool_info(out_, library_));
    for (const auto& k : test::all_frame_keys()) writer.write_frame(test::synthetic_frame(k.scene_id, k.image_id, k.is_validation));
    writer.finalize();
  }
  fs::path library_;
  fs::path out_;
};

TEST_F(DatasetWriterOutputs, CocoAnnotationsMatchTheVisibleMasks) {
  write_all();
  EXPECT_EQ(ttool::read_file(out_ / "coco" / "labels.txt"), "auger_drill_bit_20_120\ntwist_drill_bit_8_90\n");
  const json coco = json::parse(ttool::read_file(out_ / "coco" / "instances_train.json"));
  ASSERT_EQ(coco.at("categories").size(), 2u);
  EXPECT_EQ(coco["categories"][0].at("name"), "auger_drill_bit_20_120");
  EXPECT_EQ(coco["categories"][1].at("id"), 2);
  EXPECT_EQ(coco["categories"][1].at("supercategory"), "twist_drill_bit");
  // Training scenes 0 (two tools) and 2 (one tool), three images each.
  ASSERT_EQ(coco.at("images").size(), 6u);
  ASSERT_EQ(coco.at("annotations").size(), 9u);
  int checked = 0;
  for (const json& a : coco["annotations"]) {
    const json& image = coco["images"][a.at("image_id").get<std::size_t>() - 1];
    EXPECT_EQ(image.at("id"), a.at("image_id"));
    EXPECT_TRUE(fs::exists(out_ / image.at("file_name").get<std::string>())) << image.at("file_name");
    const DatasetFrame frame =
        test::synthetic_frame(image.at("bop_scene_id").get<int>(), image.at("bop_im_id").get<int>(), false);
    const FrameInstance& instance = frame.instances[a.at("bop_gt_idx").get<std::size_t>()];
    EXPECT_EQ(a.at("category_id").get<int>(), instance.obj_id);
    EXPECT_EQ(a.at("iscrowd").get<int>(), 0);
    const auto expected = frame.render.visible_mask(instance.instance_id);
    EXPECT_EQ(decode_rle(a.at("segmentation")), expected);
    long area = 0;
    int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
    for (int y = 0; y < test::kFrameHeight; ++y) {
      for (int x = 0; x < test::kFrameWidth; ++x) {
        if (!expected[static_cast<std::size_t>(y) * test::kFrameWidth + x]) continue;
        ++area;
        x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
      }
    }
    EXPECT_EQ(a.at("area").get<long>(), area);
    EXPECT_EQ(a.at("bbox").get<std::vector<int>>(), (std::vector<int>{x0, y0, x1 - x0 + 1, y1 - y0 + 1}));
    ++checked;
  }
  EXPECT_EQ(checked, 9);
  const json val = json::parse(ttool::read_file(out_ / "coco" / "instances_val.json"));
  EXPECT_EQ(val.at("images").size(), 6u);
  EXPECT_EQ(val["images"][0].at("file_name"), "bop/val_pbr/000001/rgb/000000.png");
}

TEST_F(DatasetWriterOutputs, ImageFolderSplitsByScene) {
  write_all();
  // Only single-tool frames (scenes 2 and 3) are classification images; scene 3 is validation.
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(out_ / "classify")) {
    if (e.is_regular_file()) files.push_back(e.path().lexically_relative(out_).generic_string());
  }
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"classify/labels.txt",
                                             "classify/train/auger_drill_bit_20_120/000002_000000.png",
                                             "classify/train/auger_drill_bit_20_120/000002_000001.png",
                                             "classify/train/auger_drill_bit_20_120/000002_000002.png",
                                             "classify/val/auger_drill_bit_20_120/000003_000000.png",
                                             "classify/val/auger_drill_bit_20_120/000003_000001.png",
                                             "classify/val/auger_drill_bit_20_120/000003_000002.png"}));
  EXPECT_EQ(ttool::read_file(out_ / "classify/val/auger_drill_bit_20_120/000003_000001.png"),
            ttool::read_file(out_ / "bop/val_pbr/000003/rgb/000001.png"));
}

TEST_F(DatasetWriterOutputs, MosaicTilesOutlinedThumbnails) {
  write_all();
  auto in = OIIO::ImageInput::open((out_ / "mosaic.jpg").string());
  ASSERT_TRUE(in);
  // 12 frames: 8 columns × 2 rows of 240×180 cells, 2 px apart.
  EXPECT_EQ(in->spec().width, 2 + 8 * 242);
  EXPECT_EQ(in->spec().height, 2 + 2 * 182);
  // The thumbnail of a two-tool frame outlines tool 1 in red and tool 2 in green.
  auto thumb = OIIO::ImageInput::open((out_ / "records" / "000000" / "000001.thumb.png").string());
  ASSERT_TRUE(thumb);
  std::vector<std::uint8_t> px(240 * 180 * 3);
  ASSERT_TRUE(thumb->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, px.data()));
  int red = 0, green = 0;
  for (std::size_t i = 0; i < px.size(); i += 3) {
    red += px[i] == 255 && px[i + 1] == 64 && px[i + 2] == 64;
    green += px[i] == 64 && px[i + 1] == 220 && px[i + 2] == 64;
  }
  // Outlines of a ~40 px disk and a ~100×30 px bar at 3.75× scale, less the label text.
  EXPECT_GT(red, 60);
  EXPECT_GT(green, 100);
}

TEST_F(DatasetWriterOutputs, InconsistentInputIsRefusedWithTheFix) {
  DatasetInfo info = test::two_tool_info(out_, library_);
  DatasetWriter writer(info);
  DatasetFrame frame = test::synthetic_frame(0, 0, false);
  frame.instances[1].obj_id = 1;
  EXPECT_NE(error_of([&] { writer.write_frame(frame); }).find("obj_id 1"), std::string::npos);
  frame = test::synthetic_frame(0, 0, false);
  frame.render.full_masks.erase(9);
  EXPECT_NE(error_of([&] { writer.write_frame(frame); }).find("full_object_masks = true"), std::string::npos);
  frame = test::synthetic_frame(0, 0, false);
  frame.rgb8.pop_back();
  EXPECT_NE(error_of([&] { writer.write_frame(frame); }).find("complete render"), std::string::npos);
  frame = test::synthetic_frame(0, 1000000, false);
  EXPECT_NE(error_of([&] { writer.write_frame(frame); }).find("6-digit"), std::string::npos);
  EXPECT_FALSE(writer.has_frame(0, 0));

  // One scene, two splits: finalize names the scene.
  writer.write_frame(test::synthetic_frame(2, 0, false));
  writer.write_frame(test::synthetic_frame(2, 1, true));
  EXPECT_NE(error_of([&] { writer.finalize(); }).find("scene 2 has both training and validation"), std::string::npos);

  DatasetInfo bad = info;
  bad.rgb_extension = ".exr";
  EXPECT_NE(error_of([&] { DatasetWriter{bad}; }).find("use .png or .jpg"), std::string::npos);
  bad = info;
  bad.write_bop = false;
  EXPECT_NE(error_of([&] { DatasetWriter{bad}; }).find("turn the BOP writer on"), std::string::npos);
  bad = info;
  bad.tool_ids.push_back("no_such_tool");
  EXPECT_NE(error_of([&] { DatasetWriter{bad}; }).find("no_such_tool"), std::string::npos);
}

TEST_F(DatasetWriterOutputs, JpegImagesAndNoBop) {
  DatasetInfo info = test::two_tool_info(out_, library_);
  info.write_bop = false;
  info.write_coco = false;
  info.rgb_extension = ".jpg";
  DatasetWriter writer(info);
  DatasetFrame frame = test::synthetic_frame(2, 0, false);
  frame.render.full_masks.clear();  // not needed without BOP
  writer.write_frame(frame);
  writer.finalize();
  EXPECT_FALSE(fs::exists(out_ / "bop"));
  const std::string jpeg = ttool::read_file(out_ / "classify/train/auger_drill_bit_20_120/000002_000000.jpg");
  ASSERT_GT(jpeg.size(), 3u);
  EXPECT_EQ(static_cast<unsigned char>(jpeg[0]), 0xFF);
  EXPECT_EQ(static_cast<unsigned char>(jpeg[1]), 0xD8);
  EXPECT_TRUE(fs::exists(out_ / "mosaic.jpg"));
}

}  // namespace
}  // namespace ttool::render
