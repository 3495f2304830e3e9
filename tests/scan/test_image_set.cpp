// Photo checks before structure from motion: unreadable, mismatched, duplicate and blurry photos.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "test_data.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"
#include "ttool/scan/image_set.hpp"

namespace {

// A textured photo: random blobs, distinct per seed.
cv::Mat texture(unsigned seed, int w = 320, int h = 240) {
  std::mt19937 rng(seed);
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(128, 128, 128));
  std::uniform_int_distribution<int> x(0, w), y(0, h), r(3, 25), c(0, 255);
  for (int i = 0; i < 300; ++i) cv::circle(img, {x(rng), y(rng)}, r(rng), cv::Scalar(c(rng), c(rng), c(rng)), cv::FILLED);
  return img;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ttool::Error& e) {
    return e.what();
  }
  return "";
}

TEST(ImageSet, CorruptMismatchedAndDuplicatePhotosAreSkippedAndNamed) {
  const auto dir = ttool::test::scratch_dir("image_set_mixed");
  for (unsigned i = 0; i < 6; ++i) cv::imwrite((dir / ("p" + std::to_string(i) + ".jpg")).string(), texture(i));
  // A truncated JPEG, as a copy interrupted half-way leaves it.
  const std::string bytes = ttool::read_file(dir / "p0.jpg");
  ttool::write_file_atomic(dir / "p6_corrupt.jpg", bytes.substr(0, bytes.size() / 2));
  cv::imwrite((dir / "p7_small.png").string(), texture(7, 160, 120));
  cv::imwrite((dir / "p8_same.png").string(), texture(3));
  cv::Mat blurred;
  cv::GaussianBlur(texture(9), blurred, {0, 0}, 6.0);
  cv::imwrite((dir / "p9_blurry.png").string(), blurred);
  ttool::write_file_atomic(dir / "notes.txt", "not a photo");
  ttool::write_file_atomic(dir / "p5_garbage.png", "not a png at all");

  ttool::scan::ImageSet set = ttool::scan::check_images(dir);
  EXPECT_EQ(set.found, 11u);
  ASSERT_EQ(set.rejected.size(), 4u);
  EXPECT_EQ(set.rejected[0].image, "p5_garbage.png");
  EXPECT_NE(set.rejected[0].reason.find("cannot be decoded"), std::string::npos) << set.rejected[0].reason;
  set.rejected.erase(set.rejected.begin());
  EXPECT_EQ(set.rejected[0].image, "p6_corrupt.jpg");
  EXPECT_NE(set.rejected[0].reason.find("JPEG is truncated"), std::string::npos) << set.rejected[0].reason;
  EXPECT_EQ(set.rejected[1].image, "p7_small.png");
  EXPECT_NE(set.rejected[1].reason.find("160x120"), std::string::npos) << set.rejected[1].reason;
  EXPECT_EQ(set.rejected[2].image, "p8_same.png");
  EXPECT_NE(set.rejected[2].reason.find("duplicates p3.jpg"), std::string::npos) << set.rejected[2].reason;
  EXPECT_EQ(set.usable.size(), 7u);
  ASSERT_EQ(set.warnings.size(), 1u);
  EXPECT_NE(set.warnings[0].find("p9_blurry.png looks blurry"), std::string::npos) << set.warnings[0];
}

TEST(ImageSet, TooFewOrTooManyLostIsFatalAndSaysWhy) {
  const auto two = ttool::test::scratch_dir("image_set_two");
  for (unsigned i = 0; i < 2; ++i) cv::imwrite((two / ("p" + std::to_string(i) + ".jpg")).string(), texture(i));
  const std::string few = message_of([&] { ttool::scan::check_images(two); });
  EXPECT_NE(few.find("only 2 of the 2 images"), std::string::npos) << few;
  EXPECT_NE(few.find("at least 3"), std::string::npos) << few;

  const auto lost = ttool::test::scratch_dir("image_set_lost");
  for (unsigned i = 0; i < 3; ++i) cv::imwrite((lost / ("p" + std::to_string(i) + ".jpg")).string(), texture(i));
  for (int i = 0; i < 4; ++i) ttool::write_file_atomic(lost / ("bad" + std::to_string(i) + ".jpg"), "garbage");
  const std::string many = message_of([&] { ttool::scan::check_images(lost); });
  EXPECT_NE(many.find("4 of the 7 images"), std::string::npos) << many;
  EXPECT_NE(many.find("bad0.jpg"), std::string::npos) << many;

  const std::string none = message_of([&] { ttool::scan::check_images(ttool::test::scratch_dir("image_set_empty")); });
  EXPECT_NE(none.find("holds no images"), std::string::npos) << none;
  const std::string missing = message_of([&] { ttool::scan::check_images("/nonexistent/photos"); });
  EXPECT_NE(missing.find("/nonexistent/photos"), std::string::npos) << missing;
}

TEST(ImageSet, RealKermitPhotosAreAllUsableAndSharp) {
  TTOOL_REAL_DATA_OR_SKIP(data);
  const ttool::scan::ImageSet set = ttool::scan::check_images(data / "sfm" / "kermit");
  EXPECT_EQ(set.usable.size(), 11u);
  EXPECT_TRUE(set.rejected.empty());
  EXPECT_TRUE(set.warnings.empty()) << set.warnings.front();
}

}  // namespace
