#pragma once
// A COLMAP sparse model (cameras, images, points3D) in memory, and its text and binary files as
// COLMAP 3.8 writes them. docs/formats/colmap-model.md describes the files. Cameras use ttool's
// pixel convention in memory (the top-left pixel's centre is (0, 0)); the 0.5 px shift to COLMAP's
// convention happens only in the files, for cameras and for 2D observations alike.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "ttool/core/camera.hpp"

namespace ttool {

struct ColmapImage {
  int image_id = 0;
  int camera_id = 0;
  std::string name;  // relative to the image folder, '/'-separated
  // World → camera (COLMAP's qvec/tvec), translation in the model's length unit.
  Eigen::Isometry3d camera_from_world = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector2d> keypoints;   // pixels, ttool convention
  std::vector<std::int64_t> point3d_ids;    // per keypoint, -1 when not triangulated

  Eigen::Vector3d centre() const { return camera_from_world.inverse().translation(); }
};

struct ColmapTrackElement {
  int image_id = 0;
  int keypoint_index = 0;
};

struct ColmapPoint {
  std::int64_t point3d_id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  std::array<std::uint8_t, 3> rgb{0, 0, 0};
  double error = 0.0;  // mean reprojection error, px
  std::vector<ColmapTrackElement> track;
};

struct SparseModel {
  std::map<int, Camera> cameras;
  std::map<int, ColmapImage> images;
  std::map<std::int64_t, ColmapPoint> points;
};

// Reads cameras/images/points3D from `dir`, preferring .bin when both forms are there. Throws
// ttool::Error naming the file and the fault for a missing or malformed file.
SparseModel read_sparse_model(const std::filesystem::path& dir);
// One form only: cameras.txt/images.txt/points3D.txt, or the .bin files.
SparseModel read_sparse_model_text(const std::filesystem::path& dir);
SparseModel read_sparse_model_binary(const std::filesystem::path& dir);
// Cross-references: every image's camera exists, every track names an existing image and one of
// its keypoints, and that keypoint points back at the point. Throws ttool::Error naming `dir`.
void check_sparse_model(const SparseModel& model, const std::filesystem::path& dir);
// True when `dir` holds the three files of either form.
bool has_sparse_model(const std::filesystem::path& dir);
// Writes cameras.txt, images.txt and points3D.txt (or the .bin files) into `dir`, each file
// atomically; the output is byte-identical for identical models.
void write_sparse_model_text(const SparseModel& model, const std::filesystem::path& dir);
void write_sparse_model_binary(const SparseModel& model, const std::filesystem::path& dir);

// The model after x_new = s·R·x + t (cameras, points, and nothing else changes).
SparseModel transformed(const SparseModel& model, double scale, const Eigen::Matrix3d& rotation,
                        const Eigen::Vector3d& translation);

}  // namespace ttool
