// Lighting variation: which map, how bright, what colour, which way round.
#include <cmath>
#include <map>
#include <memory>
#include <mutex>

#include "recipe_internal.hpp"
#include "ttool/render/environment.hpp"
#include "ttool/render/image.hpp"

namespace ttool::render::recipe_detail {

namespace {

// Planck's law at wavelength `nm`, up to a constant factor.
double planck(double nm, double kelvin) {
  constexpr double c2 = 1.4387769e7;  // h c / k in nm·K
  const double l = nm;
  return 1.0 / (l * l * l * l * l * (std::exp(c2 / (l * kelvin)) - 1.0));
}

// Mean radiance of an equirectangular map over the sphere (rows weighted by sin θ).
double mean_luminance(const Image& image) {
  double sum = 0.0;
  double weight = 0.0;
  for (int y = 0; y < image.height; ++y) {
    const double w = std::sin(M_PI * (y + 0.5) / image.height);
    for (int x = 0; x < image.width; ++x) sum += w * luminance(image.pixel(x, y));
    weight += w * image.width;
  }
  return weight > 0.0 ? sum / weight : 0.0;
}

// Maps differ in absolute brightness by orders of magnitude (a studio vs a sunset); scaling each
// to one mean radiance makes `intensity` mean the same for all of them. 0.3 puts a grey floor lit
// by an average map in the middle of the filmic curve.
constexpr double kMeanRadiance = 0.3;
std::shared_ptr<const Image> normalised_map(const std::filesystem::path& path) {
  static std::mutex mutex;
  static std::map<std::filesystem::path, std::shared_ptr<const Image>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[path];
  if (!slot) {
    auto copy = std::make_shared<Image>(*load_image(path));
    const double mean = mean_luminance(*copy);
    const float scale = mean > 0.0 ? static_cast<float>(kMeanRadiance / mean) : 1.0f;
    for (float& v : copy->rgb) v *= scale;
    slot = copy;
  }
  return slot;
}

std::shared_ptr<const Image> tinted(const Image& source, const Rgb& tint) {
  auto out = std::make_shared<Image>(source);
  for (std::size_t i = 0; i < out->rgb.size(); i += 3) {
    out->rgb[i] *= tint[0];
    out->rgb[i + 1] *= tint[1];
    out->rgb[i + 2] *= tint[2];
  }
  return out;
}

}  // namespace

Rgb blackbody_tint(double kelvin) {
  // Representative wavelengths of the sRGB primaries' spectral bands.
  const double nm[3] = {610.0, 550.0, 465.0};
  Rgb tint;
  for (int c = 0; c < 3; ++c) tint[c] = static_cast<float>(planck(nm[c], kelvin) / planck(nm[c], 6500.0));
  return tint / luminance(tint);
}

EnvironmentChoice sample_environment_choice(const RecipeLighting& lighting, RecipeRandom& rng) {
  EnvironmentChoice choice;
  const bool procedural = lighting.hdri_maps.empty() || rng.chance(lighting.procedural_probability);
  choice.map = procedural ? -1 : rng.index(static_cast<int>(lighting.hdri_maps.size()));
  choice.procedural_seed = static_cast<std::uint32_t>(rng.next_u64());
  choice.intensity = rng.log_uniform(lighting.intensity);
  choice.kelvin = rng.uniform(lighting.temperature_k);
  choice.yaw_deg = rng.uniform(lighting.rotation_deg);
  return choice;
}

EnvironmentDesc make_environment(const RecipeLighting& lighting, const EnvironmentChoice& choice,
                                 const Eigen::Vector3d& up_world, const Eigen::Vector3d& toward_world) {
  std::shared_ptr<const Image> base;
  if (choice.map >= 0) {
    base = normalised_map(lighting.hdri_maps.at(static_cast<std::size_t>(choice.map)));
  } else {
    auto workshop = std::make_shared<Image>(make_workshop_environment(choice.procedural_seed, 512));
    const double mean = mean_luminance(*workshop);
    for (float& v : workshop->rgb) v *= static_cast<float>(kMeanRadiance / std::max(mean, 1e-6));
    base = workshop;
  }
  EnvironmentDesc env;
  env.image = tinted(*base, blackbody_tint(choice.kelvin));
  env.intensity = static_cast<float>(choice.intensity);
  env.world_from_env = orient_environment(up_world, toward_world, choice.yaw_deg);
  env.visible_to_camera = true;
  return env;
}

EnvironmentDesc sample_environment(const RecipeLighting& lighting, RecipeRandom& rng, const Eigen::Vector3d& up_world,
                                   const Eigen::Vector3d& toward_world) {
  return make_environment(lighting, sample_environment_choice(lighting, rng), up_world, toward_world);
}

}  // namespace ttool::render::recipe_detail
