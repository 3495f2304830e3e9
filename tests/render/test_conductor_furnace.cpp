// White-furnace tests of the rough conductor: its directional albedo can never exceed 1, is
// close to 1 for a smooth perfect reflector, and VNDF sampling agrees with brute-force
// integration of eval().
#include <gtest/gtest.h>

#include <iostream>

#include "mc_estimate.hpp"
#include "ttool/render/bsdf.hpp"

namespace ttool::render {
namespace {

// F ≈ 1 at every angle: a conductor with a huge extinction coefficient.
Conductor perfect_reflector(float roughness, float anisotropic) {
  Conductor c;
  c.eta = Rgb(1.0f, 1.0f, 1.0f);
  c.k = Rgb(1e4f, 1e4f, 1e4f);
  c.roughness = roughness;
  c.anisotropic = anisotropic;
  return c;
}

TEST(ConductorFurnace, PerfectReflectorHasFresnelOne) {
  for (float c : {1.0f, 0.5f, 0.1f, 0.01f}) EXPECT_GT(fresnel_conductor(c, 1.0f, 1e4f), 0.9999f) << c;
}

TEST(ConductorFurnace, AlbedoNeverExceedsOne) {
  double worst = 0.0;
  for (float roughness : {0.05f, 0.2f, 0.5f, 0.8f, 1.0f}) {
    for (float anisotropic : {0.0f, 0.5f, 0.9f}) {
      const auto bsdf = make_bsdf(perfect_reflector(roughness, anisotropic));
      for (double theta : {0.0, 20.0, 40.0, 60.0, 75.0, 85.0}) {
        for (double phi : {0.0, 45.0, 90.0}) {
          const auto wo = test::direction_at(theta, phi);
          const auto e = test::sampled_albedo(*bsdf, {}, wo, 20000, 3);
          worst = std::max(worst, e.mean);
          EXPECT_LE(e.mean, 1.0 + 3.0 * e.standard_error + 1e-4)
              << "roughness " << roughness << " anisotropic " << anisotropic << " theta " << theta;
        }
      }
    }
  }
  std::cout << "largest conductor albedo (F = 1): " << worst << "\n";
}

TEST(ConductorFurnace, SmoothPerfectReflectorKeepsAlmostAllEnergy) {
  double lowest = 1.0;
  for (float anisotropic : {0.0f, 0.5f, 0.9f}) {
    const auto bsdf = make_bsdf(perfect_reflector(0.05f, anisotropic));
    for (double theta : {0.0, 30.0, 60.0, 75.0, 85.0}) {
      for (double phi : {0.0, 45.0, 90.0}) {
        const auto e = test::sampled_albedo(*bsdf, {}, test::direction_at(theta, phi), 4000, 5);
        lowest = std::min(lowest, e.mean);
        EXPECT_GE(e.mean, 0.95) << "anisotropic " << anisotropic << " theta " << theta << " phi " << phi;
      }
    }
  }
  std::cout << "smallest smooth conductor albedo (F = 1, roughness 0.05): " << lowest << "\n";
}

TEST(ConductorFurnace, SteelAndChromeAlbedoStaysBelowOne) {
  for (const Conductor& c :
       {Conductor::steel(0.3f, 0.7f), Conductor::chrome(0.1f, 0.0f), Conductor::steel(0.9f, 0.0f)}) {
    const auto bsdf = make_bsdf(c);
    for (double theta : {0.0, 45.0, 80.0}) {
      const auto e = test::sampled_albedo(*bsdf, {}, test::direction_at(theta, 30.0), 20000, 9);
      EXPECT_LE(e.mean, 1.0);
      // Single scattering loses energy at grazing angles on rough metal; the floor guards
      // against a broken Fresnel term (F ≥ 0.5 for these metals).
      EXPECT_GT(e.mean, 0.1);
      if (theta == 0.0 && c.roughness <= 0.3f) {
        EXPECT_GT(e.mean, 0.5);
      }
    }
  }
}

TEST(ConductorFurnace, VisibleNormalSamplingMatchesUniformIntegration) {
  double worst_sigma = 0.0;
  for (float roughness : {0.4f, 0.7f, 1.0f}) {
    for (float anisotropic : {0.0f, 0.8f}) {
      const auto bsdf = make_bsdf(Conductor::steel(roughness, anisotropic));
      for (double theta : {0.0, 45.0, 75.0}) {
        const auto wo = test::direction_at(theta, 60.0);
        const auto vndf = test::sampled_albedo(*bsdf, {}, wo, 40000, 21);
        const auto uniform = test::uniform_albedo(*bsdf, {}, wo, 400000, 22);
        const double sigma = std::hypot(vndf.standard_error, uniform.standard_error);
        worst_sigma = std::max(worst_sigma, std::abs(vndf.mean - uniform.mean) / sigma);
        EXPECT_NEAR(vndf.mean, uniform.mean, 4.0 * sigma + 2e-3)
            << "roughness " << roughness << " anisotropic " << anisotropic << " theta " << theta;
      }
    }
  }
  std::cout << "VNDF vs uniform: largest difference " << worst_sigma << " standard errors\n";
}

TEST(ConductorFurnace, SampleWeightIsEvalOverPdf) {
  const auto bsdf = make_bsdf(Conductor::steel(0.35f, 0.6f));
  const Eigen::Vector3f wo = test::direction_at(50.0, 20.0);
  int checked = 0;
  for (int i = 0; i < 2000; ++i) {
    SampleStream rng(4, 4, static_cast<std::uint64_t>(i));
    const auto s = bsdf->sample({}, wo, rng.next3());
    if (!s) continue;
    const Rgb expected = bsdf->eval({}, wo, s->wi) / bsdf->pdf({}, wo, s->wi);
    EXPECT_NEAR(s->weight[1], expected[1], 1e-3f * std::max(1.0f, expected[1]));
    EXPECT_NEAR(s->pdf, bsdf->pdf({}, wo, s->wi), 1e-3f * s->pdf);
    ++checked;
  }
  EXPECT_GT(checked, 1500);
}

// Brushing: highlights stretch across the brush, so reflected directions spread more in the
// across-brush (local y) plane than along it.
TEST(ConductorFurnace, BrushedLobeIsWiderAcrossTheBrush) {
  const auto bsdf = make_bsdf(Conductor::steel(0.4f, 0.9f));
  const Eigen::Vector3f wo(0.0f, 0.0f, 1.0f);
  double spread_x = 0.0;
  double spread_y = 0.0;
  for (int i = 0; i < 5000; ++i) {
    SampleStream rng(6, 6, static_cast<std::uint64_t>(i));
    const auto s = bsdf->sample({}, wo, rng.next3());
    if (!s) continue;
    spread_x += s->wi.x() * s->wi.x();
    spread_y += s->wi.y() * s->wi.y();
  }
  EXPECT_GT(spread_y, 4.0 * spread_x);
}

}  // namespace
}  // namespace ttool::render
