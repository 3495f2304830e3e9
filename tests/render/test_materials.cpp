// The dielectric, painted and emissive materials, the Fresnel terms and the procedural patterns.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <complex>
#include <iostream>

#include "mc_estimate.hpp"
#include "test_data.hpp"
#include "ttool/core/error.hpp"
#include "ttool/render/bsdf.hpp"
#include "ttool/render/image.hpp"

namespace ttool::render {
namespace {

TEST(Fresnel, ConductorAtNormalIncidenceMatchesTheClosedForm) {
  for (const auto& [n, k] : {std::pair{2.9114f, 3.0893f}, std::pair{0.18299f, 3.4242f}, std::pair{1.5f, 0.0f}}) {
    const float expected = ((n - 1) * (n - 1) + k * k) / ((n + 1) * (n + 1) + k * k);
    EXPECT_NEAR(fresnel_conductor(1.0f, n, k), expected, 1e-5f);
  }
  // Steel (iron) reflects about 53 % (red) at normal incidence and most grazing light.
  const Conductor steel = Conductor::steel(0.2f, 0.0f);
  EXPECT_NEAR(fresnel_conductor(1.0f, steel.eta, steel.k)[0], 0.531f, 0.002f);
  EXPECT_GT(fresnel_conductor(0.01f, steel.eta, steel.k)[0], 0.9f);
  EXPECT_LT(fresnel_conductor(0.5f, steel.eta, steel.k)[0], fresnel_conductor(0.1f, steel.eta, steel.k)[0]);
}

// The renderer evaluates the conductor Fresnel term in real arithmetic; the textbook form is
// the complex one. They must agree at every angle, for metals and for k = 0 (a dielectric).
TEST(Fresnel, ConductorRealFormEqualsTheComplexFormula) {
  const auto complex_form = [](double cos_i, double eta, double k) {
    const std::complex<double> n(eta, k);
    const std::complex<double> cos_t = std::sqrt(1.0 - (1.0 - cos_i * cos_i) / (n * n));
    const std::complex<double> r_p = (n * cos_i - cos_t) / (n * cos_i + cos_t);
    const std::complex<double> r_s = (cos_i - n * cos_t) / (cos_i + n * cos_t);
    return 0.5 * (std::norm(r_p) + std::norm(r_s));
  };
  double worst = 0.0;
  for (const auto& [n, k] : {std::pair{2.9114f, 3.0893f}, std::pair{0.18299f, 3.4242f}, std::pair{1.5f, 0.0f},
                             std::pair{3.2f, 3.7f}, std::pair{1.0f, 1e4f}}) {
    for (int i = 0; i <= 200; ++i) {
      const float c = static_cast<float>(i) / 200.0f;
      worst = std::max(worst, std::abs(fresnel_conductor(c, n, k) - complex_form(c, n, k)));
    }
  }
  EXPECT_LT(worst, 2e-6) << "largest difference between the real and the complex form";
}

TEST(Fresnel, DielectricMatchesTheClosedFormAndSpecularMapping) {
  EXPECT_NEAR(fresnel_dielectric(1.0f, 1.5f), 0.04f, 1e-5f);
  EXPECT_NEAR(fresnel_dielectric(0.0f, 1.5f), 1.0f, 1e-5f);
  // Principled specular 0.5 is F0 = 0.04, i.e. IOR 1.5.
  EXPECT_NEAR(ior_from_principled_specular(0.5f), 1.5f, 1e-4f);
}

TEST(Materials, PrincipledRoughnessMapping) {
  const Conductor c = Conductor::steel(0.5f, 0.8f);
  const float aspect = std::sqrt(1.0f - 0.9f * 0.8f);
  EXPECT_FLOAT_EQ(c.alpha_across_brush(), 0.25f / aspect);
  EXPECT_FLOAT_EQ(c.alpha_along_brush(), 0.25f * aspect);
}

TEST(Materials, LambertAlbedoIsItsColour) {
  Diffuse d;
  d.albedo = Rgb(0.3f, 0.6f, 0.9f);
  d.specular = 0.0f;
  const auto bsdf = make_bsdf(d);
  const auto props = bsdf->at({Eigen::Vector3f::Zero()});
  for (double theta : {0.0, 50.0, 85.0}) {
    const auto e = test::sampled_albedo(*bsdf, props, test::direction_at(theta, 0.0), 1000, 1);
    EXPECT_NEAR(e.mean, 0.6, 1e-5);  // cosine sampling of a Lambertian: every weight is the albedo
    const auto u = test::uniform_albedo(*bsdf, props, test::direction_at(theta, 0.0), 200000, 2);
    EXPECT_NEAR(u.mean, 0.6, 4.0 * u.standard_error);
  }
}

TEST(Materials, CoatedDiffuseConservesEnergyAndSamplesConsistently) {
  double worst = 0.0;
  for (float roughness : {0.05f, 0.3f, 0.7f, 1.0f}) {
    Diffuse d;
    d.albedo = Rgb(1.0f, 1.0f, 1.0f);
    d.specular = 0.5f;
    d.roughness = roughness;
    const auto bsdf = make_bsdf(d);
    const auto props = bsdf->at({Eigen::Vector3f::Zero()});
    for (double theta : {0.0, 40.0, 70.0, 85.0}) {
      const auto wo = test::direction_at(theta, 10.0);
      const auto s = test::sampled_albedo(*bsdf, props, wo, 40000, 7);
      worst = std::max(worst, s.mean);
      EXPECT_LE(s.mean, 1.0 + 3.0 * s.standard_error + 2e-3) << "roughness " << roughness << " theta " << theta;
      // Up to 70° little is lost; at grazing angles the rough coat's masking takes a share.
      if (theta <= 70.0) {
        EXPECT_GT(s.mean, 0.85) << "roughness " << roughness << " theta " << theta;
      }
      if (roughness >= 0.3f) {
        const auto u = test::uniform_albedo(*bsdf, props, wo, 400000, 8);
        EXPECT_NEAR(s.mean, u.mean, 4.0 * std::hypot(s.standard_error, u.standard_error) + 2e-3)
            << "roughness " << roughness << " theta " << theta;
      }
    }
  }
  std::cout << "largest white coated-diffuse albedo: " << worst << "\n";
}

TEST(Materials, PaintWearExposesAboutTheRequestedFraction) {
  PaintedMetal paint;
  paint.wear = 0.3f;
  paint.wear_scale_mm = 2.0f;
  const auto bsdf = make_bsdf(paint);
  int bare = 0;
  constexpr int kPoints = 20000;
  SampleStream rng(3, 3, 3);
  for (int i = 0; i < kPoints; ++i) {
    const Eigen::Vector3f p = 200.0f * rng.next3();
    bare += bsdf->at({p}).bare_metal ? 1 : 0;
  }
  const double fraction = static_cast<double>(bare) / kPoints;
  std::cout << "worn fraction for wear 0.3: " << fraction << "\n";
  EXPECT_NEAR(fraction, 0.3, 0.05);
  PaintedMetal intact;
  const auto unworn = make_bsdf(intact);
  EXPECT_FALSE(unworn->at({Eigen::Vector3f(1.0f, 2.0f, 3.0f)}).bare_metal);
}

TEST(Materials, WoodGrainIsDeterministicAndShowsRings) {
  Diffuse d;
  d.wood = WoodGrain{};
  const auto a = make_bsdf(d);
  const auto b = make_bsdf(d);
  // Across the grain the colour alternates between earlywood and latewood.
  float lightest = 1.0f;
  float darkest = 0.0f;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3f p(10.0f, 0.1f * i, 5.0f);
    const Rgb ca = a->at({p}).albedo;
    EXPECT_EQ(ca[0], b->at({p}).albedo[0]);
    lightest = std::min(lightest, ca[0]);
    darkest = std::max(darkest, ca[0]);
  }
  EXPECT_GT(darkest - lightest, 0.12f);
  WoodGrain other;
  other.seed = 2;
  d.wood = other;
  const auto c = make_bsdf(d);
  int differ = 0;
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3f p(3.0f * i, 7.0f, 1.0f);
    differ += a->at({p}).albedo[0] != c->at({p}).albedo[0] ? 1 : 0;
  }
  EXPECT_GT(differ, 25);
}

TEST(Materials, EmitterReflectsNothing) {
  const auto bsdf = make_bsdf(Emitter{{3.0f, 2.0f, 1.0f}, false});
  ASSERT_NE(bsdf->emitter(), nullptr);
  EXPECT_EQ(bsdf->emitter()->radiance[0], 3.0f);
  EXPECT_FALSE(bsdf->sample({}, Eigen::Vector3f::UnitZ(), Eigen::Vector3f(0.5f, 0.5f, 0.5f)).has_value());
}

// Writes a small 8-bit sRGB PNG whose texel (x, y) encodes its own position.
std::filesystem::path write_test_texture(const std::filesystem::path& dir, int width, int height) {
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(width) * height * 3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      std::uint8_t* p = &pixels[(static_cast<std::size_t>(y) * width + x) * 3];
      p[0] = static_cast<std::uint8_t>(16 * x);
      p[1] = static_cast<std::uint8_t>(32 * y);
      p[2] = 200;
    }
  }
  const auto path = dir / "texture.png";
  auto out = OIIO::ImageOutput::create(path.string());
  EXPECT_TRUE(out && out->open(path.string(), OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::UINT8)));
  EXPECT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, pixels.data()));
  out->close();
  return path;
}

TEST(Materials, TextureIsReadAsLinearColourAndProjectedInMillimetres) {
  const auto path = write_test_texture(ttool::test::scratch_dir("texture"), 16, 8);
  const auto image = load_image(path);
  ASSERT_EQ(image->width, 16);
  ASSERT_EQ(image->height, 8);
  // 8-bit files are sRGB-encoded: 200 decodes to 0.578.
  EXPECT_NEAR(image->pixel(3, 5)[2], srgb_decode(200.0f / 255.0f), 1e-6f);
  EXPECT_NEAR(image->pixel(3, 5)[0], srgb_decode(48.0f / 255.0f), 1e-6f);
  Diffuse d;
  d.specular = 0.0f;
  d.texture =
      TextureMap{path, Eigen::Vector3d::Zero(), Eigen::Vector3d(50.0, 0.0, 0.0), Eigen::Vector3d(0.0, 25.0, 0.0)};
  const auto bsdf = make_bsdf(d);
  // The texel centre (i + 0.5) / size sits at that fraction of the 50 mm × 25 mm tile.
  for (const auto& [tx, ty] : {std::pair{3, 5}, std::pair{10, 1}, std::pair{0, 7}}) {
    const Eigen::Vector3f p(50.0f * (tx + 0.5f) / 16.0f, 25.0f * (ty + 0.5f) / 8.0f, 0.0f);
    const Rgb expected = image->pixel(tx, ty);
    const Rgb got = bsdf->at({p}).albedo;
    EXPECT_NEAR(got[0], expected[0], 1e-5f);
    EXPECT_NEAR(got[1], expected[1], 1e-5f);
    // Tiles repeat every 50 mm along u and 25 mm along v.
    EXPECT_NEAR(bsdf->at({p + Eigen::Vector3f(100.0f, -25.0f, 0.0f)}).albedo[1], expected[1], 1e-4f);
  }
  // Halfway between two texel centres the lookup is their mean.
  const Eigen::Vector3f between(50.0f * 4.0f / 16.0f, 25.0f * 2.5f / 8.0f, 0.0f);
  EXPECT_NEAR(bsdf->at({between}).albedo[0], 0.5f * (image->pixel(3, 2)[0] + image->pixel(4, 2)[0]), 1e-5f);
}

TEST(Materials, MissingTextureNamesTheFile) {
  Diffuse d;
  d.texture = TextureMap{"/nonexistent/wood.png", {}, Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0)};
  try {
    make_bsdf(d);
    FAIL() << "expected ttool::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/wood.png"), std::string::npos);
  }
}

}  // namespace
}  // namespace ttool::render
