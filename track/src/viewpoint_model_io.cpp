// The tracker model file (docs/formats/tracker-model.md): explicit little-endian fields, so the
// bytes are the same on every machine and identical models give identical files.
#include <cmath>
#include <cstring>

#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"
#include "ttool/track/viewpoint_model.hpp"

namespace ttool::track {

namespace {

constexpr char kMagic[8] = {'T', 'T', 'O', 'O', 'L', 'T', 'R', 'K'};
constexpr std::size_t kShaBytes = 64;

class Writer {
 public:
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
  }
  void f32(float v) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, 4);
    u32(bits);
  }
  void f64(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, 8);
    u64(bits);
  }
  void bytes(const char* data, std::size_t n) { out_.append(data, n); }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(const std::string& bytes, const std::string& source) : bytes_(bytes), source_(source) {}
  std::uint64_t unsigned_le(int n) {
    need(static_cast<std::size_t>(n));
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes_[pos_ + static_cast<std::size_t>(i)])) << (8 * i);
    pos_ += static_cast<std::size_t>(n);
    return v;
  }
  std::uint32_t u32() { return static_cast<std::uint32_t>(unsigned_le(4)); }
  float f32() {
    const auto bits = static_cast<std::uint32_t>(unsigned_le(4));
    float v;
    std::memcpy(&v, &bits, 4);
    return finite(v);
  }
  double f64() {
    const std::uint64_t bits = unsigned_le(8);
    double v;
    std::memcpy(&v, &bits, 8);
    return finite(v);
  }
  std::string bytes(std::size_t n) {
    need(n);
    std::string s = bytes_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  bool at_end() const { return pos_ == bytes_.size(); }
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(source_ + " is not a valid tracker model (" + what + "); rebuild it with `ttool library prepare-tracker`.");
  }

 private:
  void need(std::size_t n) const {
    if (bytes_.size() - pos_ < n) fail("it ends early");
  }
  template <typename T>
  T finite(T v) const {
    if (!std::isfinite(v)) fail("it holds a non-finite number");
    return v;
  }
  const std::string& bytes_;
  const std::string& source_;
  std::size_t pos_ = 0;
};

}  // namespace

std::string to_tracker_model_bytes(const ViewpointModel& model) {
  Writer w;
  w.bytes(kMagic, sizeof kMagic);
  w.u32(ViewpointModel::kFormatVersion);
  w.u32(static_cast<std::uint32_t>(model.views.size()));
  w.u32(static_cast<std::uint32_t>(model.points_per_view));
  w.u32(static_cast<std::uint32_t>(kDepthOffsetCount));
  w.u32(static_cast<std::uint32_t>(model.image_size));
  for (int i = 0; i < 3; ++i) w.f64(model.centre_mm[i]);
  w.f64(model.bounding_radius_mm);
  w.f64(model.sphere_radius_mm);
  w.f64(model.depth_offset_stride_mm);
  std::string sha = model.model_sha256;
  sha.resize(kShaBytes, '\0');
  w.bytes(sha.data(), kShaBytes);
  for (const View& view : model.views) {
    for (int i = 0; i < 3; ++i) w.f32(view.direction[i]);
    w.u32(static_cast<std::uint32_t>(view.points.size()));
    for (const ContourPoint& p : view.points) {
      for (int i = 0; i < 3; ++i) w.f32(p.position[i]);
      for (int i = 0; i < 3; ++i) w.f32(p.normal[i]);
      w.f32(p.foreground_distance);
      w.f32(p.background_distance);
      for (float d : p.depth_offsets) w.f32(d);
    }
  }
  return w.take();
}

ViewpointModel tracker_model_from_bytes(const std::string& bytes, const std::string& source) {
  Reader r(bytes, source);
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) r.fail("no TTOOLTRK header");
  r.bytes(sizeof kMagic);
  if (r.u32() != ViewpointModel::kFormatVersion) r.fail("unknown format version");
  ViewpointModel model;
  const std::uint32_t view_count = r.u32();
  model.points_per_view = static_cast<int>(r.u32());
  if (r.u32() != static_cast<std::uint32_t>(kDepthOffsetCount)) r.fail("unexpected depth offset count");
  model.image_size = static_cast<int>(r.u32());
  for (int i = 0; i < 3; ++i) model.centre_mm[i] = r.f64();
  model.bounding_radius_mm = r.f64();
  model.sphere_radius_mm = r.f64();
  model.depth_offset_stride_mm = r.f64();
  std::string sha = r.bytes(kShaBytes);
  sha.erase(sha.find_last_not_of('\0') + 1);
  model.model_sha256 = sha;
  if (view_count == 0 || view_count > 1'000'000) r.fail("implausible view count");
  model.views.resize(view_count);
  for (View& view : model.views) {
    for (int i = 0; i < 3; ++i) view.direction[i] = r.f32();
    const std::uint32_t count = r.u32();
    if (count > 100'000) r.fail("implausible point count");
    view.points.resize(count);
    for (ContourPoint& p : view.points) {
      for (int i = 0; i < 3; ++i) p.position[i] = r.f32();
      for (int i = 0; i < 3; ++i) p.normal[i] = r.f32();
      p.foreground_distance = r.f32();
      p.background_distance = r.f32();
      for (float& d : p.depth_offsets) d = r.f32();
    }
  }
  if (!r.at_end()) r.fail("it has trailing bytes");
  return model;
}

void write_tracker_model(const ViewpointModel& model, const std::filesystem::path& path) {
  write_file_atomic(path, to_tracker_model_bytes(model));
}

ViewpointModel read_tracker_model(const std::filesystem::path& path) {
  return tracker_model_from_bytes(read_file(path), path.string());
}

}  // namespace ttool::track
