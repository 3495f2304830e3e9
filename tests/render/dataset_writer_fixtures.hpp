#pragma once
// Synthetic dataset frames with known geometry, a two-tool library, and whole-directory
// comparison, for the dataset writer tests.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "../core/test_library_fixtures.hpp"
#include "test_data.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/library.hpp"
#include "ttool/render/dataset_writer.hpp"

namespace ttool::render::test {

inline constexpr int kFrameWidth = 64;
inline constexpr int kFrameHeight = 48;

// Tool 1 (auger, Ø20 × 120) and tool 2 (twist, Ø8 × 90), cylinders on +z.
inline std::filesystem::path make_two_tool_library(const std::filesystem::path& dir) {
  ToolLibrary library = ToolLibrary::create_or_open(dir);
  const auto auger = ttool::test::cylinder_mesh(10.0, 120.0, 24, 3);
  library.add(ttool::test::drill_entry("auger_drill_bit_20_120", auger, 20.0, 120.0), auger);
  const auto twist = ttool::test::cylinder_mesh(4.0, 90.0, 16, 2);
  ToolEntry entry = ttool::test::drill_entry("twist_drill_bit_8_90", twist, 8.0, 90.0);
  entry.typology = "twist_drill_bit";
  library.add(entry, twist);
  return dir;
}

inline DatasetInfo two_tool_info(const std::filesystem::path& out, const std::filesystem::path& library) {
  DatasetInfo info;
  info.out_dir = out;
  info.recipe_name = "test";
  info.tool_ids = {"auger_drill_bit_20_120", "twist_drill_bit_8_90"};
  info.library_root = library;
  info.write_bop = true;
  info.write_classify = true;
  info.write_coco = true;
  info.depth_mm_per_unit = 0.1;
  return info;
}

inline Camera frame_camera() {
  return Camera::radial_tangential(kFrameWidth, kFrameHeight, 50.0, 51.0, 31.7, 23.4, {-0.2, 0.05, 0.001, -0.002});
}

// A disk (tool 1, instance 3) partly hidden by a bar (tool 2, instance 9) in front of it, over a
// floor (unlabelled) on the lower rows; the upper rows see nothing. Scenes >= 2 show tool 1 alone,
// so they reach the ImageFolder. The geometry moves with the ids so every frame differs.
inline DatasetFrame synthetic_frame(int scene_id, int image_id, bool is_validation) {
  DatasetFrame frame;
  frame.scene_id = scene_id;
  frame.image_id = image_id;
  frame.is_validation = is_validation;
  frame.camera = frame_camera();
  frame.world_from_camera = Eigen::Translation3d(5.0 * scene_id, -2.0, 100.0 + image_id) *
                            Eigen::AngleAxisd(0.1 * image_id + 0.3, Eigen::Vector3d(1, 2, 3).normalized());
  const bool with_bar = scene_id < 2;
  RenderOutput& r = frame.render;
  r.width = kFrameWidth;
  r.height = kFrameHeight;
  const std::size_t n = static_cast<std::size_t>(kFrameWidth) * kFrameHeight;
  r.rgb.assign(n * 3, 0.0f);
  r.instance_mask.assign(n, 0);
  r.depth_z.assign(n, 0.0f);
  r.depth_ray.assign(n, 0.0f);
  r.valid.assign(n, 1);
  std::vector<std::uint8_t> disk(n, 0), bar(n, 0);
  const double cx = 20.0 + image_id % 7;
  const double cy = 18.0 + scene_id % 5;
  for (int y = 0; y < kFrameHeight; ++y) {
    for (int x = 0; x < kFrameWidth; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * kFrameWidth + x;
      const bool in_disk = std::hypot(x - cx, y - cy) <= 11.0;
      const bool in_bar = with_bar && x >= 24 && x < 50 && y >= 14 + image_id % 3 && y < 22 + image_id % 3;
      disk[i] = in_disk ? 1 : 0;
      bar[i] = in_bar ? 1 : 0;
      if (in_bar) {
        r.instance_mask[i] = 9;
        r.depth_z[i] = 250.25f + 0.5f * static_cast<float>(x);
      } else if (in_disk) {
        r.instance_mask[i] = 3;
        r.depth_z[i] = 300.0f + 0.37f * static_cast<float>(x + y);
      } else if (y >= 34) {
        r.depth_z[i] = 900.0f + 3.0f * static_cast<float>(y);
      }
      r.depth_ray[i] = r.depth_z[i] * 1.05f;
    }
  }
  r.full_masks[3] = disk;
  if (with_bar) r.full_masks[9] = bar;
  frame.rgb8.resize(n * 3);
  for (std::size_t i = 0; i < frame.rgb8.size(); ++i) {
    frame.rgb8[i] = static_cast<std::uint8_t>((i * 7 + static_cast<std::size_t>(scene_id * 31 + image_id * 17)) % 251);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (r.instance_mask[i] == 3) frame.rgb8[i * 3] = 250;
    if (r.instance_mask[i] == 9) frame.rgb8[i * 3 + 1] = 250;
  }
  FrameInstance auger;
  auger.tool_id = "auger_drill_bit_20_120";
  auger.obj_id = 1;
  auger.instance_id = 3;
  auger.camera_from_model = Eigen::Translation3d(10.0, -20.0, 300.0 + image_id) *
                            Eigen::AngleAxisd(0.2 + 0.05 * image_id, Eigen::Vector3d(0, 1, 1).normalized());
  frame.instances.push_back(auger);
  if (with_bar) {
    FrameInstance twist;
    twist.tool_id = "twist_drill_bit_8_90";
    twist.obj_id = 2;
    twist.instance_id = 9;
    twist.camera_from_model = Eigen::Translation3d(-5.0, 3.5, 250.0) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY());
    frame.instances.push_back(twist);
  }
  return frame;
}

struct FrameKey {
  int scene_id;
  int image_id;
  bool is_validation;
};

// Scenes 0 and 2 train, 1 and 3 validation; 3 images each.
inline std::vector<FrameKey> all_frame_keys() {
  std::vector<FrameKey> keys;
  for (int scene = 0; scene < 4; ++scene)
    for (int image = 0; image < 3; ++image) keys.push_back({scene, image, scene % 2 == 1});
  return keys;
}

// Every regular file under `dir` by relative path, with its bytes.
inline std::map<std::string, std::string> directory_contents(const std::filesystem::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) {
      files[entry.path().lexically_relative(dir).generic_string()] = ttool::read_file(entry.path());
    }
  }
  return files;
}

// Expects two directories to hold the same files with the same bytes; returns the file count.
inline std::size_t expect_same_directory(const std::filesystem::path& a, const std::filesystem::path& b) {
  const auto fa = directory_contents(a);
  const auto fb = directory_contents(b);
  for (const auto& [name, bytes] : fa) {
    const auto it = fb.find(name);
    if (it == fb.end()) {
      ADD_FAILURE() << name << " is only in " << a;
    } else if (it->second != bytes) {
      ADD_FAILURE() << name << " differs between " << a << " and " << b;
    }
  }
  for (const auto& [name, bytes] : fb) {
    if (!fa.count(name)) ADD_FAILURE() << name << " is only in " << b;
  }
  return fa.size();
}

template <typename T>
std::vector<T> read_single_channel(const std::filesystem::path& path, OIIO::TypeDesc type, int* width = nullptr,
                                   int* height = nullptr) {
  auto in = OIIO::ImageInput::open(path.string());
  EXPECT_TRUE(in) << path;
  if (!in) return {};
  const OIIO::ImageSpec spec = in->spec();
  EXPECT_EQ(spec.nchannels, 1) << path;
  EXPECT_EQ(spec.format, type) << path;
  std::vector<T> values(static_cast<std::size_t>(spec.width) * spec.height);
  EXPECT_TRUE(in->read_image(0, 0, 0, 1, type, values.data()));
  if (width) *width = spec.width;
  if (height) *height = spec.height;
  return values;
}

}  // namespace ttool::render::test
