#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>

#include "ttool/core/error.hpp"
#include "ttool/render/environment.hpp"
#include "ttool/render/microfacet.hpp"

namespace ttool::render {
namespace {

float row_sin_theta(int y, int height) {
  return std::sin(kPi * (static_cast<float>(y) + 0.5f) / static_cast<float>(height));
}

// Lighting reads the map as piecewise constant per pixel, so the density is exactly
// proportional to each pixel's luminance times sin θ (its solid angle): a light sample's
// luminance / pdf is then the same for every pixel. A small uniform floor keeps every direction
// reachable by light sampling.
std::vector<float> sampling_weights_of(const Image& image) {
  const int w = image.width;
  const int h = image.height;
  std::vector<float> weights(static_cast<std::size_t>(w) * h);
  double total = 0.0;
  for (int y = 0; y < h; ++y) {
    const float sin_theta = row_sin_theta(y, h);
    for (int x = 0; x < w; ++x) {
      const float value = luminance(image.pixel(x, y)) * sin_theta;
      weights[static_cast<std::size_t>(y) * w + x] = value;
      total += value;
    }
  }
  const float floor = static_cast<float>(1e-4 * total / static_cast<double>(weights.size()));
  for (int y = 0; y < h; ++y) {
    const float sin_theta = row_sin_theta(y, h);
    for (int x = 0; x < w; ++x) weights[static_cast<std::size_t>(y) * w + x] += floor * sin_theta;
  }
  return weights;
}

std::vector<float> row_sums(const std::vector<float>& weights, int width, int height) {
  std::vector<float> sums(height, 0.0f);
  for (int y = 0; y < height; ++y) {
    double sum = 0.0;
    for (int x = 0; x < width; ++x) sum += weights[static_cast<std::size_t>(y) * width + x];
    sums[y] = static_cast<float>(sum);
  }
  return sums;
}

const std::shared_ptr<const Image>& checked(const std::shared_ptr<const Image>& image) {
  if (!image || image->width < 2 || image->height < 2) {
    throw Error("the environment map is empty; give an equirectangular HDR image of at least 2 × 2 pixels.");
  }
  return image;
}

}  // namespace

void EnvironmentLight::FreeDeleter::operator()(void* p) const { std::free(p); }

Eigen::Vector2f equirect_uv_from_direction(const Eigen::Vector3f& d) {
  if (!d.allFinite()) return {0.0f, 0.0f};
  float u = 0.5f - std::atan2(d.y(), d.x()) / (2.0f * kPi);
  if (u >= 1.0f) u -= 1.0f;
  if (u < 0.0f) u += 1.0f;
  const float v = std::acos(std::clamp(d.z(), -1.0f, 1.0f)) / kPi;
  return {std::min(u, std::nextafter(1.0f, 0.0f)), std::clamp(v, 0.0f, std::nextafter(1.0f, 0.0f))};
}

Eigen::Vector3f equirect_direction_from_uv(const Eigen::Vector2f& uv) {
  const float phi = kPi - 2.0f * kPi * uv.x();
  const float theta = kPi * uv.y();
  const float s = std::sin(theta);
  return {s * std::cos(phi), s * std::sin(phi), std::cos(theta)};
}

EnvironmentLight::EnvironmentLight(std::shared_ptr<const Image> image, const Eigen::Matrix3f& world_from_env,
                                   float intensity)
    : image_(checked(image)),
      world_from_env_(world_from_env),
      env_from_world_(world_from_env.transpose()),
      intensity_(intensity),
      weights_(sampling_weights_of(*image_)),
      rows_(row_sums(weights_, image_->width, image_->height)) {
  const int w = image_->width;
  const int h = image_->height;
  const std::size_t count = static_cast<std::size_t>(w) * h;
  blocks_per_row_ = (w + kBlock - 1) / kBlock;
  const std::size_t blocks = static_cast<std::size_t>(blocks_per_row_) * h;
  constexpr std::size_t kHugePage = 2u << 20;
  const std::size_t used = count * (sizeof(Texel) + sizeof(float)) + blocks * sizeof(float);
  const std::size_t bytes = (used + kHugePage - 1) / kHugePage * kHugePage;
  void* memory = std::aligned_alloc(kHugePage, bytes);
  if (!memory) throw Error("out of memory for the environment map's sampling tables; use a smaller map.");
#ifdef MADV_HUGEPAGE
  madvise(memory, bytes, MADV_HUGEPAGE);
#endif
  memory_.reset(memory);
  Texel* texels = static_cast<Texel*>(memory);
  std::uninitialized_default_construct_n(texels, count);
  float* cdf_end = reinterpret_cast<float*>(texels + count);
  std::uninitialized_default_construct_n(cdf_end, count);
  float* block_end = cdf_end + count;
  std::uninitialized_default_construct_n(block_end, blocks);
  for (int y = 0; y < h; ++y) {
    const float* row = &weights_[static_cast<std::size_t>(y) * w];
    float* row_cdf = cdf_end + static_cast<std::size_t>(y) * w;
    double sum = 0.0;
    for (int x = 0; x < w; ++x) sum += row[x];
    const float row_density = rows_.bin_density(y);
    double running = 0.0;
    for (int x = 0; x < w; ++x) {
      running += row[x];
      row_cdf[x] = sum > 0.0 ? static_cast<float>(running / sum) : static_cast<float>(x + 1) / static_cast<float>(w);
      const float column_density = sum > 0.0 ? static_cast<float>(row[x] / sum * w) : 1.0f;
      Texel& t = texels[static_cast<std::size_t>(y) * w + x];
      t.radiance = intensity_ * image_->pixel(x, y);
      t.pdf_area = row_density * column_density;
    }
    row_cdf[w - 1] = 1.0f;
    for (int b = 0; b < blocks_per_row_; ++b) {
      block_end[static_cast<std::size_t>(y) * blocks_per_row_ + b] = row_cdf[std::min((b + 1) * kBlock, w) - 1];
    }
  }
  texels_ = texels;
  cdf_end_ = cdf_end;
  block_end_ = block_end;
}

std::size_t EnvironmentLight::texel_index(const Eigen::Vector3f& d_env) const {
  const Eigen::Vector2f uv = equirect_uv_from_direction(d_env);
  const int x = std::min(static_cast<int>(uv.x() * static_cast<float>(image_->width)), image_->width - 1);
  const int y = std::min(static_cast<int>(uv.y() * static_cast<float>(image_->height)), image_->height - 1);
  return static_cast<std::size_t>(y) * image_->width + x;
}

int EnvironmentLight::row_block(int row, float u) const {
  // The first block whose last cdf value exceeds u; the row's last value is 1 > u.
  const float* block_end = block_end_ + static_cast<std::size_t>(row) * blocks_per_row_;
  // Ask for all of the row's lines at once, so that the search waits for one miss, not one per
  // step.
  constexpr int kFloatsPerLine = 64 / sizeof(float);
  for (int b = 0; b < blocks_per_row_; b += kFloatsPerLine) __builtin_prefetch(block_end + b);
  return static_cast<int>(std::upper_bound(block_end, block_end + (blocks_per_row_ - 1), u) - block_end);
}

Rgb EnvironmentLight::radiance(const Eigen::Vector3f& direction_world) const {
  return texels_[texel_index(env_from_world_ * direction_world)].radiance;
}

Rgb EnvironmentLight::background(const Eigen::Vector3f& direction_world) const {
  const Eigen::Vector2f uv = equirect_uv_from_direction(env_from_world_ * direction_world);
  return intensity_ * image_->bilinear_equirect(uv.x(), uv.y());
}

float EnvironmentLight::pdf(const Eigen::Vector3f& direction_world) const { return evaluate(direction_world).pdf; }

EnvironmentLight::Lookup EnvironmentLight::locate(const Eigen::Vector3f& direction_world) const {
  const Eigen::Vector3f d = env_from_world_ * direction_world;
  const std::size_t index = texel_index(d);
  __builtin_prefetch(&texels_[index]);
  return {direction_world, d, index};
}

EnvironmentLight::Sample EnvironmentLight::evaluate(const Eigen::Vector3f& direction_world) const {
  return evaluate(locate(direction_world));
}

EnvironmentLight::Sample EnvironmentLight::evaluate(const Lookup& lookup) const {
  const Eigen::Vector3f& d = lookup.direction_env;
  const Texel& t = texels_[lookup.texel];
  // sin θ straight from the direction (no sin(acos z)): exact where sample() made it, and
  // accurate near the poles.
  const float length_squared = d.squaredNorm();
  const float sin_theta = length_squared > 0.0f ? std::sqrt((d.x() * d.x() + d.y() * d.y()) / length_squared) : 0.0f;
  const float pdf =
      sin_theta > 1e-6f && std::isfinite(sin_theta) ? t.pdf_area / (2.0f * kPi * kPi * sin_theta) : 0.0f;
  return {lookup.direction_world, t.radiance, pdf};
}

EnvironmentLight::PendingSample EnvironmentLight::begin_sample(const Eigen::Vector2f& u) const {
  PendingSample pending{u, rows_.sample(u.y()), 0};
  const int row = pending.row.bin;
  pending.block = row_block(row, u.x());
  // The block's cdf values (one cache line, and the line before for the block's first pixel's
  // left edge) and its Texels (four lines).
  const int w = image_->width;
  const std::size_t first = static_cast<std::size_t>(row) * w + static_cast<std::size_t>(pending.block) * kBlock;
  const std::size_t count = std::min<std::size_t>(kBlock, static_cast<std::size_t>(row + 1) * w - first);
  __builtin_prefetch(cdf_end_ + first);
  if (pending.block > 0) __builtin_prefetch(cdf_end_ + first - 1);
  constexpr std::size_t kTexelsPerLine = 64 / sizeof(Texel);
  for (std::size_t i = 0; i < count; i += kTexelsPerLine) __builtin_prefetch(texels_ + first + i);
  __builtin_prefetch(texels_ + first + count - 1);
  return pending;
}

std::optional<EnvironmentLight::Sample> EnvironmentLight::sample(const Eigen::Vector2f& u) const {
  return sample(begin_sample(u));
}

std::optional<EnvironmentLight::Sample> EnvironmentLight::sample(const PendingSample& pending) const {
  const Eigen::Vector2f& u = pending.u;
  const auto& v = pending.row;
  const int row = v.bin;
  const int w = image_->width;
  const float* cdf_end = cdf_end_ + static_cast<std::size_t>(row) * w;
  // The first pixel of the block whose cdf exceeds u (the block's last one does).
  const int first = pending.block * kBlock;
  const int last = std::min(first + kBlock, w) - 1;
  const int column = static_cast<int>(std::upper_bound(cdf_end + first, cdf_end + last, u.x()) - cdf_end);
  const Texel& t = texels_[static_cast<std::size_t>(row) * w + column];
  const float start = column > 0 ? cdf_end[column - 1] : 0.0f;
  const float width = cdf_end[column] - start;
  const float offset = width > 0.0f ? std::clamp((u.x() - start) / width, 0.0f, 1.0f) : 0.5f;
  float x = static_cast<float>((static_cast<double>(column) + offset) / w);
  const float upper = static_cast<float>(static_cast<double>(column + 1) / w);
  if (x >= upper) x = std::nextafter(upper, 0.0f);
  // One sin and cos each for θ and φ, shared by the direction and the pdf.
  const float theta = kPi * v.x;
  const float phi = kPi - 2.0f * kPi * x;
  const float sin_theta = std::sin(theta);
  if (!(sin_theta > 1e-6f)) return std::nullopt;
  const float pdf = t.pdf_area / (2.0f * kPi * kPi * sin_theta);
  if (!(pdf > 0.0f)) return std::nullopt;
  const Eigen::Vector3f d_env(sin_theta * std::cos(phi), sin_theta * std::sin(phi), std::cos(theta));
  const Eigen::Vector3f d = (world_from_env_ * d_env).normalized();
  return Sample{d, t.radiance, pdf};
}

}  // namespace ttool::render
