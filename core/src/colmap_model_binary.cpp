// COLMAP's cameras.bin, images.bin and points3D.bin, little-endian as COLMAP 3.8 writes them
// (docs/formats/colmap-model.md).
#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <type_traits>

#include "colmap_model_detail.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/camera_io.hpp"
#include "ttool/core/colmap_model.hpp"
#include "ttool/core/error.hpp"

namespace ttool {

namespace {

using colmap_detail::kPixelOffset;

static_assert(std::numeric_limits<double>::is_iec559, "COLMAP's binary files hold IEEE doubles");

// COLMAP's camera model ids (src/base/camera_models.h) for the models ttool cameras use.
struct ModelId {
  int id;
  const char* name;
  int params;
};
constexpr ModelId kModelIds[] = {{0, "SIMPLE_PINHOLE", 3}, {1, "PINHOLE", 4}, {2, "SIMPLE_RADIAL", 4},
                                 {3, "RADIAL", 5},         {4, "OPENCV", 8},  {5, "OPENCV_FISHEYE", 8},
                                 {6, "FULL_OPENCV", 12}};

class BinaryReader {
 public:
  explicit BinaryReader(const std::filesystem::path& path) : path_(path), data_(read_file(path)) {}

  template <typename T>
  T get(const char* what) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (data_.size() - pos_ < sizeof(T)) fail(fmt::format("the file ends inside {}", what));
    T value;
    std::memcpy(&value, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  double finite(const char* what) {
    const double v = get<double>(what);
    if (!std::isfinite(v)) fail(fmt::format("{} is not finite", what));
    return v;
  }
  std::string name() {
    const std::size_t end = data_.find('\0', pos_);
    if (end == std::string::npos) fail("the file ends inside an image name");
    std::string s = data_.substr(pos_, end - pos_);
    pos_ = end + 1;
    return s;
  }
  // A count that cannot exceed what the rest of the file could hold, so a corrupt count fails
  // cleanly instead of allocating gigabytes.
  std::uint64_t count(std::size_t bytes_each, const char* what) {
    const auto n = get<std::uint64_t>(what);
    if (bytes_each > 0 && n > (data_.size() - pos_) / bytes_each) fail(fmt::format("{} ({}) is larger than the file", what, n));
    return n;
  }
  void expect_end() {
    if (pos_ != data_.size()) fail(fmt::format("{} bytes follow the last record", data_.size() - pos_));
  }
  [[noreturn]] void fail(const std::string& fault) const {
    throw Error(fmt::format("{}: {} (at byte {}); the file is truncated or not a COLMAP 3.8 model, so run COLMAP's "
                            "mapper again or convert the text model with model_converter.",
                            path_.string(), fault, pos_));
  }

 private:
  std::filesystem::path path_;
  std::string data_;
  std::size_t pos_ = 0;
};

class BinaryWriter {
 public:
  template <typename T>
  void put(T value) {
    static_assert(std::is_trivially_copyable_v<T>);
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    data_.append(bytes, sizeof(T));
  }
  void name(const std::string& s) {
    data_ += s;
    data_ += '\0';
  }
  const std::string& data() const { return data_; }

 private:
  std::string data_;
};

std::map<int, Camera> read_cameras_binary(const std::filesystem::path& path) {
  BinaryReader in(path);
  std::map<int, Camera> cameras;
  const auto n = in.count(24, "the camera count");
  for (std::uint64_t i = 0; i < n; ++i) {
    const auto id = in.get<std::uint32_t>("a camera id");
    const auto model_id = in.get<std::int32_t>("a camera model id");
    const ModelId* model = nullptr;
    for (const auto& m : kModelIds)
      if (m.id == model_id) model = &m;
    if (!model) {
      in.fail(fmt::format("camera {} has COLMAP model id {}, which ttool does not read (it reads SIMPLE_PINHOLE, "
                          "PINHOLE, SIMPLE_RADIAL, RADIAL, OPENCV, OPENCV_FISHEYE and FULL_OPENCV)",
                          id, model_id));
    }
    const auto width = in.get<std::uint64_t>("a camera width");
    const auto height = in.get<std::uint64_t>("a camera height");
    // One camera-line parser for both forms: the doubles print exactly with fmt's shortest form.
    std::string line = fmt::format("{} {} {} {}", id, model->name, width, height);
    for (int k = 0; k < model->params; ++k) line += fmt::format(" {}", in.finite("a camera parameter"));
    ColmapCamera parsed = parse_colmap_camera_line(line, fmt::format("{} camera {}", path.string(), id));
    if (!cameras.emplace(parsed.camera_id, parsed.camera).second) in.fail(fmt::format("camera id {} appears twice", id));
  }
  in.expect_end();
  return cameras;
}

std::map<int, ColmapImage> read_images_binary(const std::filesystem::path& path) {
  BinaryReader in(path);
  std::map<int, ColmapImage> images;
  const auto n = in.count(64, "the image count");
  for (std::uint64_t i = 0; i < n; ++i) {
    ColmapImage image;
    image.image_id = static_cast<int>(in.get<std::uint32_t>("an image id"));
    std::array<double, 4> q{};
    for (auto& v : q) v = in.finite("a quaternion value");
    if (std::hypot(std::hypot(q[0], q[1]), std::hypot(q[2], q[3])) < 1e-12) in.fail("a quaternion is zero");
    Eigen::Vector3d t;
    for (int k = 0; k < 3; ++k) t[k] = in.finite("a translation value");
    image.camera_from_world = colmap_detail::pose_of(q, t);
    image.camera_id = static_cast<int>(in.get<std::uint32_t>("a camera id"));
    image.name = in.name();
    const auto points = in.count(24, "a 2D point count");
    image.keypoints.reserve(points);
    image.point3d_ids.reserve(points);
    for (std::uint64_t k = 0; k < points; ++k) {
      const double x = in.finite("a keypoint x");
      const double y = in.finite("a keypoint y");
      image.keypoints.emplace_back(x - kPixelOffset, y - kPixelOffset);
      // COLMAP's invalid id is the largest uint64, which is -1 as a signed number.
      image.point3d_ids.push_back(static_cast<std::int64_t>(in.get<std::uint64_t>("a point3D id")));
    }
    const int id = image.image_id;
    if (!images.emplace(id, std::move(image)).second) in.fail(fmt::format("image id {} appears twice", id));
  }
  in.expect_end();
  return images;
}

std::map<std::int64_t, ColmapPoint> read_points_binary(const std::filesystem::path& path) {
  BinaryReader in(path);
  std::map<std::int64_t, ColmapPoint> points;
  const auto n = in.count(51, "the point count");
  for (std::uint64_t i = 0; i < n; ++i) {
    ColmapPoint point;
    point.point3d_id = static_cast<std::int64_t>(in.get<std::uint64_t>("a point3D id"));
    for (int k = 0; k < 3; ++k) point.position[k] = in.finite("a coordinate");
    for (auto& c : point.rgb) c = in.get<std::uint8_t>("a colour");
    point.error = in.get<double>("a reprojection error");
    const auto length = in.count(8, "a track length");
    point.track.reserve(length);
    for (std::uint64_t k = 0; k < length; ++k) {
      const auto image = in.get<std::uint32_t>("a track image id");
      const auto index = in.get<std::uint32_t>("a track keypoint index");
      point.track.push_back({static_cast<int>(image), static_cast<int>(index)});
    }
    const auto id = point.point3d_id;
    if (!points.emplace(id, std::move(point)).second) in.fail(fmt::format("point3D id {} appears twice", id));
  }
  in.expect_end();
  return points;
}

std::string cameras_binary(const SparseModel& model) {
  BinaryWriter out;
  out.put<std::uint64_t>(model.cameras.size());
  for (const auto& [id, camera] : model.cameras) {
    const std::string line = format_colmap_camera_line(id, camera);
    std::istringstream tokens(line);
    std::string id_text, name;
    std::uint64_t width = 0, height = 0;
    tokens >> id_text >> name >> width >> height;
    const ModelId* model_id = nullptr;
    for (const auto& m : kModelIds)
      if (name == m.name) model_id = &m;
    if (!model_id) throw Error(fmt::format("cameras.bin: camera {} needs the COLMAP model {}, which has no binary id.", id, name));
    out.put<std::uint32_t>(static_cast<std::uint32_t>(id));
    out.put<std::int32_t>(model_id->id);
    out.put<std::uint64_t>(width);
    out.put<std::uint64_t>(height);
    // Parameters straight from the camera rather than from the text, so no digit is lost.
    const bool single = name == "SIMPLE_PINHOLE" || name == "SIMPLE_RADIAL" || name == "RADIAL";
    std::vector<double> p{camera.fx()};
    if (!single) p.push_back(camera.fy());
    p.push_back(camera.cx() + kPixelOffset);
    p.push_back(camera.cy() + kPixelOffset);
    std::vector<double> d = camera.distortion();
    d.resize(static_cast<std::size_t>(model_id->params) - p.size(), 0.0);
    p.insert(p.end(), d.begin(), d.end());
    for (double v : p) out.put<double>(v);
  }
  return out.data();
}

std::string images_binary(const SparseModel& model) {
  BinaryWriter out;
  out.put<std::uint64_t>(model.images.size());
  for (const auto& [id, image] : model.images) {
    out.put<std::uint32_t>(static_cast<std::uint32_t>(id));
    for (double v : colmap_detail::qvec_of(image.camera_from_world.linear())) out.put<double>(v);
    const Eigen::Vector3d t = image.camera_from_world.translation();
    for (int k = 0; k < 3; ++k) out.put<double>(t[k]);
    out.put<std::uint32_t>(static_cast<std::uint32_t>(image.camera_id));
    out.name(image.name);
    out.put<std::uint64_t>(image.keypoints.size());
    for (std::size_t k = 0; k < image.keypoints.size(); ++k) {
      out.put<double>(image.keypoints[k].x() + kPixelOffset);
      out.put<double>(image.keypoints[k].y() + kPixelOffset);
      const std::int64_t p3 = k < image.point3d_ids.size() ? image.point3d_ids[k] : -1;
      out.put<std::uint64_t>(static_cast<std::uint64_t>(p3));
    }
  }
  return out.data();
}

std::string points_binary(const SparseModel& model) {
  BinaryWriter out;
  out.put<std::uint64_t>(model.points.size());
  for (const auto& [id, point] : model.points) {
    out.put<std::uint64_t>(static_cast<std::uint64_t>(id));
    for (int k = 0; k < 3; ++k) out.put<double>(point.position[k]);
    for (auto c : point.rgb) out.put<std::uint8_t>(c);
    out.put<double>(point.error);
    out.put<std::uint64_t>(point.track.size());
    for (const auto& e : point.track) {
      out.put<std::uint32_t>(static_cast<std::uint32_t>(e.image_id));
      out.put<std::uint32_t>(static_cast<std::uint32_t>(e.keypoint_index));
    }
  }
  return out.data();
}

}  // namespace

SparseModel read_sparse_model_binary(const std::filesystem::path& dir) {
  SparseModel model;
  model.cameras = read_cameras_binary(dir / "cameras.bin");
  model.images = read_images_binary(dir / "images.bin");
  model.points = read_points_binary(dir / "points3D.bin");
  check_sparse_model(model, dir);
  return model;
}

void write_sparse_model_binary(const SparseModel& model, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  write_file_atomic(dir / "cameras.bin", cameras_binary(model));
  write_file_atomic(dir / "images.bin", images_binary(model));
  write_file_atomic(dir / "points3D.bin", points_binary(model));
}

}  // namespace ttool
