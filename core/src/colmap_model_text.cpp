// COLMAP's cameras.txt, images.txt and points3D.txt (docs/formats/colmap-model.md).
#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <sstream>

#include "colmap_model_detail.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/camera_io.hpp"
#include "ttool/core/colmap_model.hpp"
#include "ttool/core/error.hpp"

namespace ttool {

namespace {

using colmap_detail::kPixelOffset;

std::vector<std::string_view> tokens_of(std::string_view line) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

// Reads one line at a time and says where a fault is.
class LineReader {
 public:
  explicit LineReader(const std::filesystem::path& path) : path_(path), in_(read_file(path)) {}

  // The next line that is neither blank nor a comment; false at the end.
  bool next_record(std::string& line) {
    while (next_line(line)) {
      const auto first = line.find_first_not_of(" \t\r");
      if (first != std::string::npos && line[first] != '#') return true;
    }
    return false;
  }
  // The very next line, whatever it holds (images.txt's POINTS2D line may be empty).
  bool next_line(std::string& line) {
    if (!std::getline(in_, line)) return false;
    ++number_;
    return true;
  }

  template <typename T>
  T number(std::string_view token, std::string_view what) const {
    T value{};
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec != std::errc() || end != token.data() + token.size() ||
        (std::is_floating_point_v<T> && !std::isfinite(static_cast<double>(value)))) {
      fail(fmt::format("the {} '{}' is not a finite number", what, token));
    }
    return value;
  }
  [[noreturn]] void fail(const std::string& fault) const {
    throw Error(fmt::format("{} line {}: {}; rewrite the file with COLMAP (model_converter --output_type TXT) or ttool.",
                            path_.string(), number_, fault));
  }
  std::string where() const { return fmt::format("{} line {}", path_.string(), number_); }

 private:
  std::filesystem::path path_;
  std::istringstream in_;
  int number_ = 0;
};

std::map<int, ColmapImage> read_images_text(const std::filesystem::path& path) {
  LineReader reader(path);
  std::map<int, ColmapImage> images;
  std::string line;
  while (reader.next_record(line)) {
    const auto t = tokens_of(line);
    if (t.size() < 10) reader.fail("an image line needs IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME");
    ColmapImage image;
    image.image_id = reader.number<int>(t[0], "IMAGE_ID");
    std::array<double, 4> q{};
    for (int i = 0; i < 4; ++i) q[i] = reader.number<double>(t[1 + i], "quaternion value");
    if (std::hypot(std::hypot(q[0], q[1]), std::hypot(q[2], q[3])) < 1e-12) reader.fail("the quaternion is zero");
    Eigen::Vector3d tvec;
    for (int i = 0; i < 3; ++i) tvec[i] = reader.number<double>(t[5 + i], "translation value");
    image.camera_from_world = colmap_detail::pose_of(q, tvec);
    image.camera_id = reader.number<int>(t[8], "CAMERA_ID");
    // A name may contain spaces: it is the rest of the line after CAMERA_ID.
    const std::size_t name_start = static_cast<std::size_t>(t[9].data() - line.data());
    std::string name = line.substr(name_start);
    while (!name.empty() && (name.back() == '\r' || name.back() == ' ')) name.pop_back();
    image.name = std::move(name);
    if (!reader.next_line(line)) reader.fail(fmt::format("image {} has no POINTS2D line", image.image_id));
    const auto p = tokens_of(line);
    if (p.size() % 3 != 0) reader.fail("a POINTS2D line holds triples X Y POINT3D_ID");
    for (std::size_t i = 0; i < p.size(); i += 3) {
      image.keypoints.emplace_back(reader.number<double>(p[i], "keypoint X") - kPixelOffset,
                                   reader.number<double>(p[i + 1], "keypoint Y") - kPixelOffset);
      image.point3d_ids.push_back(reader.number<std::int64_t>(p[i + 2], "POINT3D_ID"));
    }
    const int id = image.image_id;
    if (!images.emplace(id, std::move(image)).second) reader.fail(fmt::format("IMAGE_ID {} appears twice", id));
  }
  return images;
}

std::map<std::int64_t, ColmapPoint> read_points_text(const std::filesystem::path& path) {
  LineReader reader(path);
  std::map<std::int64_t, ColmapPoint> points;
  std::string line;
  while (reader.next_record(line)) {
    const auto t = tokens_of(line);
    if (t.size() < 8 || (t.size() - 8) % 2 != 0) {
      reader.fail("a point line is POINT3D_ID X Y Z R G B ERROR followed by (IMAGE_ID POINT2D_IDX) pairs");
    }
    ColmapPoint point;
    point.point3d_id = reader.number<std::int64_t>(t[0], "POINT3D_ID");
    for (int i = 0; i < 3; ++i) point.position[i] = reader.number<double>(t[1 + i], "coordinate");
    for (int i = 0; i < 3; ++i) {
      const int c = reader.number<int>(t[4 + i], "colour value");
      if (c < 0 || c > 255) reader.fail(fmt::format("the colour value {} is outside 0..255", c));
      point.rgb[i] = static_cast<std::uint8_t>(c);
    }
    point.error = reader.number<double>(t[7], "ERROR");
    for (std::size_t i = 8; i < t.size(); i += 2) {
      point.track.push_back({reader.number<int>(t[i], "IMAGE_ID"), reader.number<int>(t[i + 1], "POINT2D_IDX")});
    }
    const auto id = point.point3d_id;
    if (!points.emplace(id, std::move(point)).second) reader.fail(fmt::format("POINT3D_ID {} appears twice", id));
  }
  return points;
}

std::string images_text(const SparseModel& model) {
  std::size_t observations = 0;
  for (const auto& [id, image] : model.images)
    for (auto p : image.point3d_ids) observations += p >= 0 ? 1 : 0;
  const double mean = model.images.empty() ? 0.0 : static_cast<double>(observations) / model.images.size();
  std::string text =
      "# Image list with two lines of data per image:\n"
      "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
      "#   POINTS2D[] as (X, Y, POINT3D_ID)\n";
  text += fmt::format("# Number of images: {}, mean observations per image: {}\n", model.images.size(), mean);
  for (const auto& [id, image] : model.images) {
    const auto q = colmap_detail::qvec_of(image.camera_from_world.linear());
    const Eigen::Vector3d t = image.camera_from_world.translation();
    text += fmt::format("{} {} {} {} {} {} {} {} {} {}\n", id, q[0], q[1], q[2], q[3], t.x(), t.y(), t.z(),
                        image.camera_id, image.name);
    std::string points;
    for (std::size_t i = 0; i < image.keypoints.size(); ++i) {
      if (i) points += ' ';
      const std::int64_t p3 = i < image.point3d_ids.size() ? image.point3d_ids[i] : -1;
      points += fmt::format("{} {} {}", image.keypoints[i].x() + kPixelOffset, image.keypoints[i].y() + kPixelOffset, p3);
    }
    text += points + "\n";
  }
  return text;
}

std::string points_text(const SparseModel& model) {
  std::size_t elements = 0;
  for (const auto& [id, point] : model.points) elements += point.track.size();
  const double mean = model.points.empty() ? 0.0 : static_cast<double>(elements) / model.points.size();
  std::string text =
      "# 3D point list with one line of data per point:\n"
      "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n";
  text += fmt::format("# Number of points: {}, mean track length: {}\n", model.points.size(), mean);
  for (const auto& [id, point] : model.points) {
    text += fmt::format("{} {} {} {} {} {} {} {}", id, point.position.x(), point.position.y(), point.position.z(),
                        point.rgb[0], point.rgb[1], point.rgb[2], point.error);
    for (const auto& e : point.track) text += fmt::format(" {} {}", e.image_id, e.keypoint_index);
    text += "\n";
  }
  return text;
}

}  // namespace

SparseModel read_sparse_model_text(const std::filesystem::path& dir) {
  SparseModel model;
  model.cameras = read_colmap_cameras_text(dir / "cameras.txt");
  model.images = read_images_text(dir / "images.txt");
  model.points = read_points_text(dir / "points3D.txt");
  check_sparse_model(model, dir);
  return model;
}

void write_sparse_model_text(const SparseModel& model, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  write_file_atomic(dir / "cameras.txt", to_colmap_cameras_text(model.cameras));
  write_file_atomic(dir / "images.txt", images_text(model));
  write_file_atomic(dir / "points3D.txt", points_text(model));
}

}  // namespace ttool
