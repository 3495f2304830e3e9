// COLMAP on real photos (shared/data/sfm/kermit, 11 photos at 640x480): every photo registers,
// and the model COLMAP wrote reads back so that ttool's cameras reproject its points.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>

#include "test_data.hpp"
#include "ttool/scan/image_set.hpp"
#include "ttool/scan/sfm.hpp"

namespace {

TEST(SfmKermit, AllElevenPhotosRegisterAndReprojectThroughTtoolCameras) {
  TTOOL_REAL_DATA_OR_SKIP(data);
  if (std::system("command -v colmap > /dev/null 2>&1") != 0) GTEST_SKIP() << "colmap is not installed (sudo apt install colmap)";
  const auto dir = data / "sfm" / "kermit";
  std::vector<std::string> names;
  for (const auto& p : ttool::scan::check_images(dir).usable) names.push_back(p.name);
  ttool::scan::SfmOptions options;
  options.max_features = 1024;  // plenty for 640x480, and 3x faster to match than the default
  options.progress = false;
  const auto start = std::chrono::steady_clock::now();
  const auto r = ttool::scan::run_sfm(dir, names, ttool::test::scratch_dir("sfm_kermit"), options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(r.model.images.size(), 11u);
  EXPECT_TRUE(r.unregistered.empty());
  EXPECT_EQ(r.models.size(), 1u);
  EXPECT_EQ(r.matcher, "exhaustive");
  EXPECT_EQ(r.camera_model, "OPENCV");
  ASSERT_EQ(r.model.cameras.size(), 1u);
  EXPECT_EQ(r.model.cameras.begin()->second.model(), ttool::CameraModel::RadialTangential);

  // COLMAP's own reprojection errors against ttool's reading of its binary model.
  double sum = 0.0, colmap_sum = 0.0;
  std::size_t n = 0;
  for (const auto& [id, point] : r.model.points) {
    colmap_sum += point.error;
    for (const auto& e : point.track) {
      const auto& image = r.model.images.at(e.image_id);
      const auto px = r.model.cameras.at(image.camera_id).project(image.camera_from_world * point.position);
      ASSERT_TRUE(px);
      sum += (*px - image.keypoints[static_cast<std::size_t>(e.keypoint_index)]).norm();
      ++n;
    }
  }
  const double mean = sum / static_cast<double>(n);
  const double colmap_mean = colmap_sum / static_cast<double>(r.model.points.size());
  std::printf("[ measured ] kermit: 11/11 registered, %zu points, mean reprojection %.3f px through ttool (COLMAP "
              "reports %.3f px), %.1f s\n",
              r.model.points.size(), mean, colmap_mean, seconds);
  EXPECT_GT(r.model.points.size(), 300u);
  EXPECT_LT(mean, 1.5);
  EXPECT_NEAR(mean, colmap_mean, 0.25);
}

}  // namespace
