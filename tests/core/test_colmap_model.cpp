// COLMAP sparse models: text and binary round trips, COLMAP's own model_converter reading and
// writing ttool's files, the similarity transform, and clear errors for broken files.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <random>

#include "run_command.hpp"
#include "test_data.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/colmap_model.hpp"
#include "ttool/core/error.hpp"

namespace {

using ttool::SparseModel;

// Two lenses, four images, 60 points each seen in 2-4 images: every field of every file.
SparseModel sample_model() {
  SparseModel m;
  m.cameras.emplace(1, ttool::Camera::radial_tangential(640, 480, 690.5, 691.25, 319.75, 240.125, {-0.17, 0.18, -0.004, 0.002}));
  m.cameras.emplace(3, ttool::Camera::fisheye(1280, 720, 562.0, 561.5, 640.25, 359.5, {0.01, -0.02, 0.003, -0.0004}));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 1; i <= 4; ++i) {
    ttool::ColmapImage image;
    image.image_id = i * 2;
    image.camera_id = i % 2 ? 1 : 3;
    image.name = "sub/image_" + std::to_string(i) + ".jpg";
    Eigen::Vector3d axis(u(rng), u(rng), u(rng));
    image.camera_from_world.linear() = Eigen::AngleAxisd(0.3 * i, axis.normalized()).toRotationMatrix();
    image.camera_from_world.translation() = Eigen::Vector3d(u(rng), u(rng), 4.0 + u(rng));
    m.images.emplace(image.image_id, image);
  }
  for (int p = 0; p < 60; ++p) {
    ttool::ColmapPoint point;
    point.point3d_id = 1000 + 3 * p;
    point.position = Eigen::Vector3d(u(rng), u(rng), u(rng));
    point.rgb = {static_cast<std::uint8_t>(p), static_cast<std::uint8_t>(255 - p), 7};
    point.error = 0.25 + 0.01 * p;
    for (auto& [id, image] : m.images) {
      if ((p + id) % 3 == 0 && point.track.size() >= 2) continue;
      point.track.push_back({id, static_cast<int>(image.keypoints.size())});
      image.keypoints.emplace_back(300 + 3.125 * p + 0.1 * id, 200 + 1.5 * p);
      image.point3d_ids.push_back(point.point3d_id);
    }
    m.points.emplace(point.point3d_id, point);
  }
  // Keypoints with no 3D point, as the mapper leaves most of them.
  m.images.begin()->second.keypoints.emplace_back(10.5, 20.25);
  m.images.begin()->second.point3d_ids.push_back(-1);
  return m;
}

void expect_same(const SparseModel& a, const SparseModel& b, double tol) {
  ASSERT_EQ(a.cameras.size(), b.cameras.size());
  for (const auto& [id, cam] : a.cameras) {
    ASSERT_TRUE(b.cameras.count(id));
    EXPECT_EQ(cam, b.cameras.at(id)) << "camera " << id;
  }
  ASSERT_EQ(a.images.size(), b.images.size());
  for (const auto& [id, im] : a.images) {
    const auto& o = b.images.at(id);
    EXPECT_EQ(im.name, o.name);
    EXPECT_EQ(im.camera_id, o.camera_id);
    EXPECT_LT((im.camera_from_world.matrix() - o.camera_from_world.matrix()).cwiseAbs().maxCoeff(), tol) << id;
    ASSERT_EQ(im.keypoints.size(), o.keypoints.size());
    for (std::size_t k = 0; k < im.keypoints.size(); ++k) {
      EXPECT_LT((im.keypoints[k] - o.keypoints[k]).norm(), tol);
      EXPECT_EQ(im.point3d_ids[k], o.point3d_ids[k]);
    }
  }
  ASSERT_EQ(a.points.size(), b.points.size());
  for (const auto& [id, p] : a.points) {
    const auto& o = b.points.at(id);
    EXPECT_LT((p.position - o.position).norm(), tol);
    EXPECT_EQ(p.rgb, o.rgb);
    EXPECT_NEAR(p.error, o.error, tol);
    ASSERT_EQ(p.track.size(), o.track.size());
    for (std::size_t k = 0; k < p.track.size(); ++k) {
      EXPECT_EQ(p.track[k].image_id, o.track[k].image_id);
      EXPECT_EQ(p.track[k].keypoint_index, o.track[k].keypoint_index);
    }
  }
}

std::string file_bytes(const std::filesystem::path& p) { return ttool::read_file(p); }

TEST(ColmapModel, TextRoundTripKeepsEveryField) {
  const auto dir = ttool::test::scratch_dir("colmap_text");
  const SparseModel m = sample_model();
  ttool::write_sparse_model_text(m, dir);
  expect_same(m, ttool::read_sparse_model(dir), 1e-12);
}

TEST(ColmapModel, BinaryRoundTripKeepsEveryField) {
  const auto dir = ttool::test::scratch_dir("colmap_bin");
  const SparseModel m = sample_model();
  ttool::write_sparse_model_binary(m, dir);
  expect_same(m, ttool::read_sparse_model(dir), 1e-12);
}

TEST(ColmapModel, TextAndBinaryGiveTheSameModelAndBytesAreDeterministic) {
  const auto text_dir = ttool::test::scratch_dir("colmap_tb_text");
  const auto bin_dir = ttool::test::scratch_dir("colmap_tb_bin");
  const auto again = ttool::test::scratch_dir("colmap_tb_again");
  const SparseModel m = sample_model();
  ttool::write_sparse_model_text(m, text_dir);
  ttool::write_sparse_model_binary(m, bin_dir);
  const auto from_text = ttool::test::scratch_dir("colmap_tb_from_text");
  ttool::write_sparse_model_text(ttool::read_sparse_model_binary(bin_dir), again);
  ttool::write_sparse_model_text(ttool::read_sparse_model_text(text_dir), from_text);
  // The binary keeps the doubles, the text their shortest exact digits: both read to one model.
  for (const char* f : {"cameras.txt", "images.txt", "points3D.txt"}) {
    EXPECT_EQ(file_bytes(from_text / f), file_bytes(again / f)) << f;
  }
  const auto bin_again = ttool::test::scratch_dir("colmap_tb_bin_again");
  ttool::write_sparse_model_binary(m, bin_again);
  for (const char* f : {"cameras.bin", "images.bin", "points3D.bin"}) {
    EXPECT_EQ(file_bytes(bin_dir / f), file_bytes(bin_again / f)) << f;
  }
}

bool have_colmap() { return std::system("command -v colmap > /dev/null 2>&1") == 0; }

TEST(ColmapModel, ColmapReadsTtoolFilesAndTtoolReadsColmapFiles) {
  if (!have_colmap()) GTEST_SKIP() << "colmap is not installed (sudo apt install colmap)";
  const SparseModel m = sample_model();
  const auto ours_bin = ttool::test::scratch_dir("colmap_ours_bin");
  const auto theirs_txt = ttool::test::scratch_dir("colmap_theirs_txt");
  ttool::write_sparse_model_binary(m, ours_bin);
  auto r = ttool::test::run_command("colmap model_converter --input_path " + ours_bin.string() + " --output_path " +
                                    theirs_txt.string() + " --output_type TXT");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_same(m, ttool::read_sparse_model_text(theirs_txt), 1e-9);

  const auto ours_txt = ttool::test::scratch_dir("colmap_ours_txt");
  const auto theirs_bin = ttool::test::scratch_dir("colmap_theirs_bin");
  ttool::write_sparse_model_text(m, ours_txt);
  r = ttool::test::run_command("colmap model_converter --input_path " + ours_txt.string() + " --output_path " +
                               theirs_bin.string() + " --output_type BIN");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_same(m, ttool::read_sparse_model_binary(theirs_bin), 1e-9);
}

TEST(ColmapModel, TransformKeepsEveryProjectionAndMovesCentres) {
  const SparseModel m = sample_model();
  const double s = 37.5;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(10, -20, 5);
  const SparseModel out = ttool::transformed(m, s, R, t);
  double worst_px = 0.0, worst_centre = 0.0;
  for (const auto& [id, im] : m.images) {
    const auto& o = out.images.at(id);
    worst_centre = std::max(worst_centre, (o.centre() - (s * R * im.centre() + t)).norm());
    const auto& cam = m.cameras.at(im.camera_id);
    for (const auto& [pid, p] : m.points) {
      const auto a = cam.project(im.camera_from_world * p.position);
      const auto b = cam.project(o.camera_from_world * out.points.at(pid).position);
      ASSERT_EQ(a.has_value(), b.has_value());
      if (a) worst_px = std::max(worst_px, (*a - *b).norm());
    }
  }
  EXPECT_LT(worst_px, 1e-9);
  EXPECT_LT(worst_centre, 1e-9);
  EXPECT_THROW(ttool::transformed(m, -1.0, R, t), ttool::Error);
}

TEST(ColmapModel, BrokenFilesNameTheFile) {
  const auto dir = ttool::test::scratch_dir("colmap_broken");
  ttool::write_sparse_model_binary(sample_model(), dir);
  const std::string bytes = file_bytes(dir / "images.bin");
  ttool::write_file_atomic(dir / "images.bin", bytes.substr(0, bytes.size() / 2));
  try {
    ttool::read_sparse_model(dir);
    FAIL() << "a truncated images.bin was read";
  } catch (const ttool::Error& e) {
    EXPECT_NE(std::string(e.what()).find("images.bin"), std::string::npos) << e.what();
  }
  const auto text = ttool::test::scratch_dir("colmap_broken_text");
  ttool::write_sparse_model_text(sample_model(), text);
  std::string points = file_bytes(text / "points3D.txt");
  points.replace(points.find("\n1000 ") + 1, 4, "x100");
  ttool::write_file_atomic(text / "points3D.txt", points);
  try {
    ttool::read_sparse_model(text);
    FAIL() << "a malformed points3D.txt was read";
  } catch (const ttool::Error& e) {
    EXPECT_NE(std::string(e.what()).find("points3D.txt line 4"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ttool::read_sparse_model(ttool::test::scratch_dir("colmap_empty")), ttool::Error);
}

}  // namespace
