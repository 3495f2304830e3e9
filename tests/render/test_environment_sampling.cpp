// Importance sampling of environment maps: the density integrates to one, agrees with the
// sampler, and the sampled directions follow the map's luminance.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <iostream>

#include "test_data.hpp"
#include "ttool/render/environment.hpp"
#include "ttool/render/microfacet.hpp"
#include "ttool/render/sample_stream.hpp"

namespace ttool::render {
namespace {

std::shared_ptr<const Image> workshop() { return std::make_shared<const Image>(make_workshop_environment(3, 256)); }

double integrate_pdf(const EnvironmentLight& env) {
  // Midpoint rule over the sphere on a grid finer than the map.
  const int nu = 2048;
  const int nv = 1024;
  double sum = 0.0;
  for (int j = 0; j < nv; ++j) {
    const double theta = M_PI * (j + 0.5) / nv;
    const double d_omega = (2.0 * M_PI / nu) * (M_PI / nv) * std::sin(theta);
    for (int i = 0; i < nu; ++i) {
      const Eigen::Vector2f uv(static_cast<float>((i + 0.5) / nu), static_cast<float>((j + 0.5) / nv));
      sum += env.pdf(equirect_direction_from_uv(uv)) * d_omega;
    }
  }
  return sum;
}

TEST(EnvironmentSampling, DirectionMappingFollowsBlender) {
  // Image centre looks along +x, a quarter to the left along +y, the top row at the zenith.
  EXPECT_LT((equirect_direction_from_uv({0.5f, 0.5f}) - Eigen::Vector3f::UnitX()).norm(), 1e-6f);
  EXPECT_LT((equirect_direction_from_uv({0.25f, 0.5f}) - Eigen::Vector3f::UnitY()).norm(), 1e-6f);
  EXPECT_LT((equirect_direction_from_uv({0.3f, 0.0f}) - Eigen::Vector3f::UnitZ()).norm(), 1e-6f);
  SampleStream rng(1, 1, 1);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector2f uv(rng.next(), 0.01f + 0.98f * rng.next());
    const Eigen::Vector2f back = equirect_uv_from_direction(equirect_direction_from_uv(uv));
    EXPECT_NEAR(std::remainder(back.x() - uv.x(), 1.0f), 0.0f, 1e-5f);
    EXPECT_NEAR(back.y(), uv.y(), 1e-5f);
  }
}

TEST(EnvironmentSampling, PdfIntegratesToOneOnTheProceduralWorkshop) {
  const EnvironmentLight env(workshop(), Eigen::Matrix3f::Identity(), 1.0f);
  const double integral = integrate_pdf(env);
  std::cout << "workshop pdf integral: " << integral << "\n";
  EXPECT_NEAR(integral, 1.0, 2e-3);
}

TEST(EnvironmentSampling, PdfIntegratesToOneOnARealHdri) {
  TTOOL_REAL_DATA_OR_SKIP(data);
  const auto image = load_image(data / "hdri" / "empty_warehouse_01_1k.hdr");
  ASSERT_EQ(image->width, 1024);
  ASSERT_EQ(image->height, 512);
  const Eigen::Matrix3f rotation = Eigen::AngleAxisf(0.7f, Eigen::Vector3f(0.3f, -0.2f, 1.0f).normalized()).matrix();
  const EnvironmentLight env(image, rotation, 2.0f);
  const double integral = integrate_pdf(env);
  std::cout << "empty_warehouse pdf integral: " << integral << "\n";
  // The map's cells are rotated against the quadrature grid, which costs the midpoint rule
  // about 1.5e-3 (deterministic, no sampling noise).
  EXPECT_NEAR(integral, 1.0, 3e-3);
}

TEST(EnvironmentSampling, SamplesFollowLuminanceAndAgreeWithPdf) {
  const auto image = workshop();
  const EnvironmentLight env(image, Eigen::Matrix3f::Identity(), 1.0f);
  // Coarse bins of 8 × 8 map pixels.
  const int bx = image->width / 8;
  const int by = image->height / 8;
  std::vector<double> observed(static_cast<std::size_t>(bx) * by, 0.0);
  constexpr int kSamples = 400000;
  int pdf_mismatches = 0;
  for (int i = 0; i < kSamples; ++i) {
    SampleStream rng(17, 0, static_cast<std::uint64_t>(i));
    const auto s = env.sample(rng.next2());
    ASSERT_TRUE(s.has_value());
    // Directions on a cell border may round into the neighbouring cell; anything else counts.
    if (std::abs(s->pdf - env.pdf(s->direction)) > 2e-3f * s->pdf + 1e-6f) ++pdf_mismatches;
    const Eigen::Vector2f uv = equirect_uv_from_direction(s->direction);
    const int x = std::min(bx - 1, static_cast<int>(uv.x() * bx));
    const int y = std::min(by - 1, static_cast<int>(uv.y() * by));
    observed[static_cast<std::size_t>(y) * bx + x] += 1.0;
  }
  // Expected share of each bin: its pixels' luminance × sin θ (what "follow luminance" means
  // on the sphere), and, exactly, the sampler's own weights.
  std::vector<double> by_luminance(observed.size(), 0.0);
  std::vector<double> by_weights(observed.size(), 0.0);
  double total_luminance = 0.0;
  double total_weights = 0.0;
  for (int y = 0; y < image->height; ++y) {
    const double sin_theta = std::sin(M_PI * (y + 0.5) / image->height);
    for (int x = 0; x < image->width; ++x) {
      const std::size_t bin = static_cast<std::size_t>(y / 8) * bx + x / 8;
      const double l = luminance(image->pixel(x, y)) * sin_theta;
      const double w = env.sampling_weights()[static_cast<std::size_t>(y) * image->width + x];
      by_luminance[bin] += l;
      by_weights[bin] += w;
      total_luminance += l;
      total_weights += w;
    }
  }
  double chi2 = 0.0;
  int dof = 0;
  double total_variation = 0.0;
  for (std::size_t b = 0; b < observed.size(); ++b) {
    const double expected = kSamples * by_weights[b] / total_weights;
    if (expected >= 20.0) {
      chi2 += (observed[b] - expected) * (observed[b] - expected) / expected;
      ++dof;
    }
    total_variation += 0.5 * std::abs(observed[b] / kSamples - by_luminance[b] / total_luminance);
  }
  EXPECT_LT(pdf_mismatches, kSamples / 2000);
  std::cout << "environment sampling: " << pdf_mismatches << " pdf mismatches (cell borders); chi2/dof " << chi2 / dof
            << " over " << dof << " bins; total variation distance to luminance " << total_variation << "\n";
  EXPECT_LT(chi2 / dof, 1.3);
  EXPECT_LT(total_variation, 0.01);
}

TEST(EnvironmentSampling, ImportanceSampledRadianceIntegralMatchesTheMapSum) {
  TTOOL_REAL_DATA_OR_SKIP(data);
  const auto image = load_image(data / "hdri" / "studio_small_03_1k.hdr");
  const EnvironmentLight env(image, Eigen::Matrix3f::Identity(), 1.0f);
  double exact = 0.0;
  for (int y = 0; y < image->height; ++y) {
    const double d_omega =
        (2.0 * M_PI / image->width) * (M_PI / image->height) * std::sin(M_PI * (y + 0.5) / image->height);
    for (int x = 0; x < image->width; ++x) exact += luminance(image->pixel(x, y)) * d_omega;
  }
  double sum = 0.0;
  double sum_sq = 0.0;
  constexpr int kSamples = 200000;
  for (int i = 0; i < kSamples; ++i) {
    SampleStream rng(5, 0, static_cast<std::uint64_t>(i));
    const auto s = env.sample(rng.next2());
    const double value = s ? luminance(env.radiance(s->direction)) / env.pdf(s->direction) : 0.0;
    sum += value;
    sum_sq += value * value;
  }
  const double mean = sum / kSamples;
  const double error = std::sqrt(std::max(0.0, sum_sq / kSamples - mean * mean) / kSamples);
  std::cout << "studio_small_03 radiance integral: importance sampled " << mean << " ± " << error << ", map sum "
            << exact << "\n";
  // Lighting reads the map as constant per pixel and samples it in proportion to luminance, so
  // every sample carries the same luminance / pdf: the estimate is exact up to float rounding.
  EXPECT_NEAR(mean, exact, 4.0 * error + 1e-4 * exact);
  EXPECT_LT(error, 1e-3 * exact);
}

// The column search runs in blocks of 16 pixels (a per-block table, then one block of the row's
// cdf) and may start before the ray that uses it is traced; both must still pick exactly the
// pixel whose cdf interval holds the number, also in the partial last block of a width that is
// not a multiple of 16 and next to very bright pixels at block edges.
TEST(EnvironmentSampling, ColumnSearchPicksThePixelWhoseCdfIntervalHoldsTheNumber) {
  const int width = 37;
  const int height = 12;
  auto image = std::make_shared<Image>(width, height);
  SampleStream pattern(9, 9, 9);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      // Red sets the weight; green and blue name the pixel, so a sample's radiance tells where it landed.
      float red = 0.05f * pattern.next();
      if ((x == 15 || x == 16 || x == 31 || x == 36) && y % 3 == 1) red = 50.0f;
      if (x == 0 && y == 5) red = 80.0f;
      image->set_pixel(x, y, Rgb(red, 1e-3f * static_cast<float>(x + 1), 1e-3f * static_cast<float>(y + 1)));
    }
  }
  const EnvironmentLight env(image, Eigen::Matrix3f::Identity(), 1.0f);
  const std::vector<float>& weights = env.sampling_weights();
  auto row_cdf = [&](int y) {
    std::vector<double> cdf(width + 1, 0.0);
    for (int x = 0; x < width; ++x) cdf[x + 1] = cdf[x] + weights[static_cast<std::size_t>(y) * width + x];
    for (double& c : cdf) c /= cdf[width];
    return cdf;
  };
  constexpr int kSamples = 200000;
  constexpr double kBorder = 1e-5;  // numbers this close to a cdf step may round either way
  int checked = 0;
  int wrong_column = 0;
  int pending_differs = 0;
  int lookup_differs = 0;
  for (int i = 0; i < kSamples; ++i) {
    SampleStream rng(23, 0, static_cast<std::uint64_t>(i));
    const Eigen::Vector2f u = rng.next2();
    const auto direct = env.sample(u);
    const auto pending = env.sample(env.begin_sample(u));
    ASSERT_TRUE(direct.has_value());
    ASSERT_TRUE(pending.has_value());
    if (direct->direction != pending->direction || direct->pdf != pending->pdf ||
        (direct->radiance != pending->radiance).any()) {
      ++pending_differs;
    }
    const auto by_direction = env.evaluate(direct->direction);
    const auto by_lookup = env.evaluate(env.locate(direct->direction));
    if (by_direction.pdf != by_lookup.pdf || (by_direction.radiance != by_lookup.radiance).any()) ++lookup_differs;
    const int x = static_cast<int>(std::lround(direct->radiance[1] * 1000.0f)) - 1;
    const int y = static_cast<int>(std::lround(direct->radiance[2] * 1000.0f)) - 1;
    ASSERT_GE(x, 0);
    ASSERT_LT(x, width);
    ASSERT_GE(y, 0);
    ASSERT_LT(y, height);
    const std::vector<double> cdf = row_cdf(y);
    const double ux = u.x();
    if (std::abs(ux - cdf[x]) < kBorder || std::abs(ux - cdf[x + 1]) < kBorder) continue;
    ++checked;
    if (!(cdf[x] <= ux && ux < cdf[x + 1])) ++wrong_column;
  }
  std::cout << "column search: " << wrong_column << " wrong of " << checked << " checked samples; " << pending_differs
            << " begin_sample/sample and " << lookup_differs << " locate/evaluate differences\n";
  EXPECT_GT(checked, kSamples * 99 / 100);
  EXPECT_EQ(wrong_column, 0);
  EXPECT_EQ(pending_differs, 0);
  EXPECT_EQ(lookup_differs, 0);
}

TEST(EnvironmentSampling, RotationTurnsTheMap) {
  const auto image = workshop();
  const Eigen::Matrix3f r = Eigen::AngleAxisf(1.1f, Eigen::Vector3f::UnitZ()).matrix();
  const EnvironmentLight plain(image, Eigen::Matrix3f::Identity(), 1.0f);
  const EnvironmentLight turned(image, r, 3.0f);
  SampleStream rng(2, 2, 2);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3f d = equirect_direction_from_uv({rng.next(), rng.next()});
    const Rgb a = plain.radiance(d) * 3.0f;
    const Rgb b = turned.radiance(r * d);
    EXPECT_NEAR(a[1], b[1], 1e-3f * std::max(1.0f, a[1]));
    EXPECT_NEAR(plain.pdf(d), turned.pdf(r * d), 1e-3f * plain.pdf(d) + 1e-6f);
  }
}

}  // namespace
}  // namespace ttool::render
