#include <algorithm>
#include <cmath>
#include <vector>

#include "noise.hpp"
#include "ttool/core/error.hpp"
#include "ttool/render/environment.hpp"
#include "ttool/render/microfacet.hpp"
#include "ttool/render/sample_stream.hpp"

namespace ttool::render {
namespace {

struct StripLight {
  float offset;       // across the strips, on the ceiling plane z = 1
  float half_width;   // across
  float half_length;  // along
};

struct Window {
  float azimuth;       // centre, radians
  float half_azimuth;  // half width, radians
  float bottom, top;   // elevation, radians
  Rgb radiance;
};

float smooth_box(float x, float half, float soft) {
  const float t = std::clamp((half - std::abs(x)) / soft + 0.5f, 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

float angle_difference(float a, float b) {
  float d = std::fmod(a - b, 2.0f * kPi);
  if (d > kPi) d -= 2.0f * kPi;
  if (d < -kPi) d += 2.0f * kPi;
  return d;
}

}  // namespace

Image make_workshop_environment(std::uint32_t seed, int width) {
  if (width < 16 || width % 2 != 0) {
    throw Error("the procedural environment width must be an even number of at least 16 pixels; pick e.g. 512.");
  }
  const int height = width / 2;
  SampleStream rng(seed, 0xE7u, 0);
  const float strip_angle = kPi * rng.next();
  const float strip_spacing = 0.55f + 0.5f * rng.next();
  const float strip_brightness = 12.0f + 10.0f * rng.next();
  const Rgb strip_colour = Rgb(1.0f, 0.96f, 0.90f) * strip_brightness;
  std::vector<StripLight> strips;
  const int strip_count = 3 + static_cast<int>(rng.next() * 3.0f);
  for (int i = 0; i < strip_count; ++i) {
    strips.push_back({(static_cast<float>(i) - 0.5f * static_cast<float>(strip_count - 1)) * strip_spacing +
                          0.2f * (rng.next() - 0.5f),
                      0.035f, 1.2f + 0.8f * rng.next()});
  }
  std::vector<Window> windows;
  const int window_count = 1 + static_cast<int>(rng.next() * 3.0f);
  const float first_azimuth = 2.0f * kPi * rng.next();
  for (int i = 0; i < window_count; ++i) {
    const float daylight = 2.0f + 4.0f * rng.next();
    windows.push_back({first_azimuth + 2.0f * kPi * static_cast<float>(i) / static_cast<float>(window_count) +
                           0.4f * (rng.next() - 0.5f),
                       0.18f + 0.2f * rng.next(), 0.12f + 0.1f * rng.next(), 0.45f + 0.15f * rng.next(),
                       Rgb(0.85f, 0.92f, 1.0f) * daylight});
  }
  const Rgb wall_colour = Rgb(0.32f, 0.30f, 0.27f) * (0.7f + 0.6f * rng.next());
  const Rgb floor_colour = Rgb(0.20f, 0.19f, 0.17f) * (0.7f + 0.6f * rng.next());
  const Rgb ceiling_colour(0.10f, 0.10f, 0.105f);
  const float cos_a = std::cos(strip_angle);
  const float sin_a = std::sin(strip_angle);

  Image image(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const Eigen::Vector2f uv((static_cast<float>(x) + 0.5f) / width, (static_cast<float>(y) + 0.5f) / height);
      const Eigen::Vector3f d = equirect_direction_from_uv(uv);
      const float elevation = std::asin(std::clamp(d.z(), -1.0f, 1.0f));
      const float azimuth = std::atan2(d.y(), d.x());
      const float texture = 1.0f + 0.25f * fractal_noise(d * 6.0f, 4, seed + 11u);
      Rgb c;
      if (elevation < 0.0f) {
        // Floor: darker towards the walls, brighter under the lights.
        c = floor_colour * texture * (0.6f + 0.5f * std::min(1.0f, -d.z() * 1.5f));
      } else if (elevation < 0.62f) {
        c = wall_colour * texture * (0.75f + 0.4f * elevation);
        for (const auto& w : windows) {
          const float across = smooth_box(angle_difference(azimuth, w.azimuth), w.half_azimuth, 0.01f);
          const float up = smooth_box(elevation - 0.5f * (w.bottom + w.top), 0.5f * (w.top - w.bottom), 0.01f);
          // Glazing bars split the window into panes.
          const float bars = std::abs(std::sin(12.0f * angle_difference(azimuth, w.azimuth))) > 0.12f ? 1.0f : 0.15f;
          c = c * (1.0f - across * up) + w.radiance * (across * up * bars);
        }
      } else {
        c = ceiling_colour * texture;
        // Strip lights on the ceiling plane z = 1.
        const float px = d.x() / d.z();
        const float py = d.y() / d.z();
        const float along = cos_a * px + sin_a * py;
        const float across = -sin_a * px + cos_a * py;
        for (const auto& s : strips) {
          const float lit =
              smooth_box(across - s.offset, s.half_width, 0.01f) * smooth_box(along, s.half_length, 0.02f);
          c = c * (1.0f - lit) + strip_colour * lit;
        }
      }
      image.set_pixel(x, y, c.max(0.0f));
    }
  }
  return image;
}

}  // namespace ttool::render
