#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <type_traits>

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

// Every pixel's cdf_end and guide again, row-major, in the Texel block right after the Texels.
struct ColumnTables {
  float* cdf_end;
  int* guide;
};
template <typename TexelT>
ColumnTables column_tables(TexelT* texels, std::size_t count) {
  auto* cdf_end = reinterpret_cast<float*>(const_cast<std::remove_const_t<TexelT>*>(texels) + count);
  return {cdf_end, reinterpret_cast<int*>(cdf_end + count)};
}

const std::shared_ptr<const Image>& checked(const std::shared_ptr<const Image>& image) {
  if (!image || image->width < 2 || image->height < 2) {
    throw Error("the environment map is empty; give an equirectangular HDR image of at least 2 × 2 pixels.");
  }
  return image;
}

}  // namespace

void EnvironmentLight::FreeDeleter::operator()(Texel* p) const { std::free(p); }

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
  {
    // Lookups land anywhere in the map: on 2 MB pages they miss the TLB far less often. The block
    // also holds, after the Texels, compact copies of every row's cdf and guide (see
    // column_tables()): the search for a column then reads 8 bytes per pixel instead of 24, which
    // keeps far more of it in cache.
    constexpr std::size_t kHugePage = 2u << 20;
    const std::size_t used = count * (sizeof(Texel) + sizeof(float) + sizeof(int));
    const std::size_t bytes = (used + kHugePage - 1) / kHugePage * kHugePage;
    void* memory = std::aligned_alloc(kHugePage, bytes);
    if (!memory) throw Error("out of memory for the environment map's sampling tables; use a smaller map.");
#ifdef MADV_HUGEPAGE
    madvise(memory, bytes, MADV_HUGEPAGE);
#endif
    auto* texels = static_cast<Texel*>(memory);
    std::uninitialized_default_construct_n(texels, count);
    std::uninitialized_default_construct_n(reinterpret_cast<float*>(texels + count), count);
    std::uninitialized_default_construct_n(reinterpret_cast<int*>(reinterpret_cast<float*>(texels + count) + count),
                                           count);
    texels_.reset(texels);
  }
  for (int y = 0; y < h; ++y) {
    const float* row = &weights_[static_cast<std::size_t>(y) * w];
    double sum = 0.0;
    for (int x = 0; x < w; ++x) sum += row[x];
    double running = 0.0;
    for (int x = 0; x < w; ++x) {
      Texel& t = texels_[static_cast<std::size_t>(y) * w + x];
      running += row[x];
      t.cdf_end = sum > 0.0 ? static_cast<float>(running / sum) : static_cast<float>(x + 1) / static_cast<float>(w);
      t.density = sum > 0.0 ? static_cast<float>(row[x] / sum * w) : 1.0f;
      t.radiance = intensity_ * image_->pixel(x, y);
    }
    texels_[static_cast<std::size_t>(y) * w + w - 1].cdf_end = 1.0f;
    int bin = 0;
    for (int x = 0; x < w; ++x) {
      const float u = static_cast<float>(x) / static_cast<float>(w);
      while (bin + 1 < w && texels_[static_cast<std::size_t>(y) * w + bin].cdf_end <= u) ++bin;
      texels_[static_cast<std::size_t>(y) * w + x].guide = bin;
    }
  }
  const ColumnTables tables = column_tables(texels_.get(), count);
  for (std::size_t i = 0; i < count; ++i) {
    tables.cdf_end[i] = texels_[i].cdf_end;
    tables.guide[i] = texels_[i].guide;
  }
}

Eigen::Vector2i EnvironmentLight::pixel_of(const Eigen::Vector2f& uv) const {
  return {std::min(static_cast<int>(uv.x() * static_cast<float>(image_->width)), image_->width - 1),
          std::min(static_cast<int>(uv.y() * static_cast<float>(image_->height)), image_->height - 1)};
}

int EnvironmentLight::sample_column(int row, float u) const {
  const int w = image_->width;
  const std::size_t count = static_cast<std::size_t>(w) * image_->height;
  const ColumnTables tables = column_tables(texels_.get(), count);
  const float* cdf_end = tables.cdf_end + static_cast<std::size_t>(row) * w;
  const int* guide = tables.guide + static_cast<std::size_t>(row) * w;
  const int k = std::min(static_cast<int>(u * static_cast<float>(w)), w - 1);
  // The answer lies between the pixels holding k / w and (k + 1) / w.
  int lo = guide[k];
  int hi = k + 1 < w ? guide[k + 1] : w - 1;
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    if (cdf_end[mid] <= u) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo;
}

Rgb EnvironmentLight::radiance(const Eigen::Vector3f& direction_world) const {
  const Eigen::Vector2i p = pixel_of(equirect_uv_from_direction(env_from_world_ * direction_world));
  return texel(p.x(), p.y()).radiance;
}

Rgb EnvironmentLight::background(const Eigen::Vector3f& direction_world) const {
  const Eigen::Vector2f uv = equirect_uv_from_direction(env_from_world_ * direction_world);
  return intensity_ * image_->bilinear_equirect(uv.x(), uv.y());
}

float EnvironmentLight::pdf(const Eigen::Vector3f& direction_world) const { return evaluate(direction_world).pdf; }

EnvironmentLight::Sample EnvironmentLight::evaluate(const Eigen::Vector3f& direction_world) const {
  const Eigen::Vector3f d = env_from_world_ * direction_world;
  const Eigen::Vector2f uv = equirect_uv_from_direction(d);
  const Eigen::Vector2i p = pixel_of(uv);
  const Texel& t = texel(p.x(), p.y());
  // sin θ straight from the direction (no sin(acos z)): exact where sample() made it, and
  // accurate near the poles.
  const float length_squared = d.squaredNorm();
  const float sin_theta = length_squared > 0.0f ? std::sqrt((d.x() * d.x() + d.y() * d.y()) / length_squared) : 0.0f;
  const float pdf = sin_theta > 1e-6f && std::isfinite(sin_theta)
                        ? rows_.pdf(uv.y()) * t.density / (2.0f * kPi * kPi * sin_theta)
                        : 0.0f;
  return {direction_world, t.radiance, pdf};
}

std::optional<EnvironmentLight::Sample> EnvironmentLight::sample(const Eigen::Vector2f& u) const {
  const auto v = rows_.sample(u.y());
  const int row = v.bin;
  const int column = sample_column(row, u.x());
  const int w = image_->width;
  const float* cdf_end = column_tables(texels_.get(), static_cast<std::size_t>(w) * image_->height).cdf_end +
                         static_cast<std::size_t>(row) * w;
  const Texel& t = texel(column, row);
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
  const float pdf = v.pdf * t.density / (2.0f * kPi * kPi * sin_theta);
  if (!(pdf > 0.0f)) return std::nullopt;
  const Eigen::Vector3f d_env(sin_theta * std::cos(phi), sin_theta * std::sin(phi), std::cos(theta));
  const Eigen::Vector3f d = (world_from_env_ * d_env).normalized();
  return Sample{d, t.radiance, pdf};
}

}  // namespace ttool::render
