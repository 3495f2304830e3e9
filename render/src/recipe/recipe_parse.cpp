// Reads recipe YAML into a Recipe (docs/formats/render-recipe.md gives every key).
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>

#include "recipe_yaml.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/camera_io.hpp"
#include "ttool/core/error.hpp"
#include "ttool/core/tool_entry.hpp"
#include "ttool/render/recipe.hpp"

namespace ttool::render {

using recipe_yaml::MapReader;

std::string_view to_string(RecipeKind kind) {
  switch (kind) {
    case RecipeKind::classifier: return "classifier";
    case RecipeKind::capture: return "capture";
    case RecipeKind::sequence: return "sequence";
  }
  return "classifier";
}

Camera Recipe::output_camera() const {
  Camera c = camera;
  if (output.crop) c = c.cropped((*output.crop)[0], (*output.crop)[1], (*output.crop)[2], (*output.crop)[3]);
  if (output.size) c = c.resized((*output.size)[0], (*output.size)[1]);
  return c;
}

int Recipe::images_per_scene() const {
  switch (kind) {
    case RecipeKind::classifier: return classifier.images_per_scene;
    case RecipeKind::capture: {
      int views = 0;
      for (const auto& ring : capture.rings) views += ring.views;
      return views;
    }
    case RecipeKind::sequence: return sequence.frames;
  }
  return 1;
}

namespace {

constexpr double kBig = 1e9;

std::string lower_extension(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// The files of `folder` with one of `extensions`, sorted by name (so the choice is reproducible).
std::vector<std::filesystem::path> files_in(MapReader& reader, const std::string& key,
                                            const std::vector<std::string>& extensions) {
  const auto folder = reader.path(key);
  std::vector<std::filesystem::path> files;
  if (!folder) return files;
  std::error_code ec;
  if (!std::filesystem::is_directory(*folder, ec)) {
    reader.fail(key, fmt::format("the folder {} does not exist; fix the path or remove the key", folder->string()));
  }
  for (const auto& entry : std::filesystem::directory_iterator(*folder)) {
    if (!entry.is_regular_file()) continue;
    if (std::find(extensions.begin(), extensions.end(), lower_extension(entry.path())) != extensions.end()) {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) reader.fail(key, fmt::format("the folder {} holds no {} files; add some or remove the key", folder->string(), extensions.front()));
  return files;
}

Camera read_camera(MapReader& section, std::string& source) {
  if (const auto calibration = section.path("calibration")) {
    source = calibration->string();
    MapReader inline_camera = section.map("inline");
    (void)inline_camera;  // the fallback is only read when the calibration is unavailable
    section.node("inline");
    return read_opencv_camera_yaml(*calibration);
  }
  if (!section.has("inline")) {
    section.fail("inline", "the calibration is not available and there is no inline camera; give `camera.calibration` "
                           "as a readable file or add `camera.inline`");
  }
  MapReader c = section.map("inline");
  const std::string model = c.choice("model", "radtan", {"pinhole", "radtan", "fisheye"});
  const int width = c.integer("width", 1280, 1, 1 << 16);
  const int height = c.integer("height", 720, 1, 1 << 16);
  const double fx = c.number("fx", 0.5 * width, 1e-6, kBig);
  const double fy = c.number("fy", 0.5 * width, 1e-6, kBig);
  const double cx = c.number("cx", 0.5 * (width - 1), -kBig, kBig);
  const double cy = c.number("cy", 0.5 * (height - 1), -kBig, kBig);
  std::vector<double> distortion;
  if (c.has("distortion")) {
    const YAML::Node d = c.node("distortion");
    if (!d.IsSequence()) c.fail("distortion", "expected a list of coefficients in OpenCV order, e.g. [k1, k2, p1, p2, k3]");
    for (const auto& v : d) {
      double x = 0.0;
      if (!YAML::convert<double>::decode(v, x)) c.fail_at(v, "distortion", "every coefficient must be a number");
      distortion.push_back(x);
    }
  } else {
    c.node("distortion");
  }
  c.finish();
  source = "inline";
  const CameraModel kind = model == "pinhole"  ? CameraModel::Pinhole
                           : model == "fisheye" ? CameraModel::Fisheye
                                                : CameraModel::RadialTangential;
  return Camera::create(kind, width, height, fx, fy, cx, cy, distortion,
                        fmt::format("{}:{}: camera.inline", section.file().string(), recipe_yaml::line_of(section.node("inline"))));
}

ToolMount read_mount(MapReader m, const ToolMount& d) {
  ToolMount mount = d;
  if (m.has("chuck_mm")) {
    const auto v = m.numbers("chuck_mm", 3);
    mount.chuck_mm = {v[0], v[1], v[2]};
  } else {
    m.node("chuck_mm");
  }
  if (m.has("disc_centre_mm")) {
    const auto v = m.numbers("disc_centre_mm", 3);
    mount.disc_centre_mm = {v[0], v[1], v[2]};
  } else {
    m.node("disc_centre_mm");
  }
  mount.axis_pitch_deg = m.number("axis_pitch_deg", d.axis_pitch_deg, -89.0, 89.0);
  mount.disc_arbor_yaw_deg = m.number("disc_arbor_yaw_deg", d.disc_arbor_yaw_deg, -90.0, 90.0);
  mount.axis_yaw_deg = m.number("axis_yaw_deg", d.axis_yaw_deg, -89.0, 89.0);
  mount.jitter_mm = m.number("jitter_mm", d.jitter_mm, 0.0, 100.0);
  mount.jitter_deg = m.number("jitter_deg", d.jitter_deg, 0.0, 30.0);
  mount.spin_deg = m.range("spin_deg", d.spin_deg, -360.0, 720.0);
  if (m.has("fixed_typologies")) {
    const YAML::Node list = m.node("fixed_typologies");
    if (!list.IsSequence()) m.fail("fixed_typologies", "expected a list of typologies, e.g. [chain_saw_blade, saber_saw_blade]");
    mount.fixed_typologies.clear();
    for (const auto& t : list) {
      if (!t.IsScalar() || t.Scalar().empty()) {
        m.fail_at(t, "fixed_typologies", "every entry must be a typology name (see `ttool library list`)");
      }
      mount.fixed_typologies.push_back(t.Scalar());
    }
  } else {
    m.node("fixed_typologies");
  }
  mount.fixed_roll_deg = m.range("fixed_roll_deg", d.fixed_roll_deg, -360.0, 720.0);
  m.finish();
  return mount;
}

PostAugmentation read_augment(MapReader a) {
  PostAugmentation p;
  p.hue_shift_deg = a.number("hue_shift_deg", p.hue_shift_deg, 0.0, 180.0);
  p.brightness = a.range("brightness", p.brightness, 0.0, 10.0);
  p.temperature_shift = a.number("temperature_shift", p.temperature_shift, 0.0, 0.9);
  p.blur_probability = a.number("blur_probability", p.blur_probability, 0.0, 1.0);
  p.blur_sigma_px = a.range("blur_sigma_px", p.blur_sigma_px, 0.0, 20.0);
  p.noise_sigma = a.range("noise_sigma", p.noise_sigma, 0.0, 64.0);
  p.jpeg_probability = a.number("jpeg_probability", p.jpeg_probability, 0.0, 1.0);
  p.jpeg_quality = a.range("jpeg_quality", p.jpeg_quality, 1.0, 100.0);
  a.finish();
  return p;
}

void read_classifier(MapReader c, ClassifierSettings& s) {
  s.images_per_scene = c.integer("images_per_scene", s.images_per_scene, 1, 1000000);
  s.mount = read_mount(c.map("mount"), s.mount);
  s.camera_pitch_down_deg = c.range("camera_pitch_down_deg", s.camera_pitch_down_deg, -30.0, 89.0);
  s.camera_height_mm = c.range("camera_height_mm", s.camera_height_mm, 100.0, 5000.0);
  s.background_images = files_in(c, "background_folder", {".jpg", ".jpeg", ".png"});
  s.background_image_probability = c.number("background_image_probability", s.background_images.empty() ? 0.0 : 0.3, 0.0, 1.0);
  if (s.background_image_probability > 0.0 && s.background_images.empty()) {
    c.fail("background_image_probability", "is above 0 but no `background_folder` with images is available; set it to 0 or add the folder");
  }
  s.timber_probability = c.number("timber_probability", s.timber_probability, 0.0, 1.0);
  s.penetration = c.range("penetration", s.penetration, 0.0, 2.0);
  s.timber_bore = c.boolean("timber_bore", s.timber_bore);
  s.clutter_boxes = c.integer("clutter_boxes", s.clutter_boxes, 0, 50);
  s.augment = read_augment(c.map("augment"));
  c.finish();
}

void read_capture(MapReader c, CaptureSettings& s) {
  const auto board = c.path("board");
  if (!board) c.fail("board", "a capture recipe needs the board it stands on: give `board: path/to/board.yaml` (made by `ttool board`)");
  s.board_yaml = *board;
  if (c.has("rings")) {
    const YAML::Node rings = c.node("rings");
    if (!rings.IsSequence() || rings.size() == 0 || rings.size() > 6) {
      c.fail("rings", "expected a list of 1 to 6 rings, each `{elevation_deg: 30, views: 12}`");
    }
    s.rings.clear();
    for (std::size_t i = 0; i < rings.size(); ++i) {
      MapReader r(rings[i], c.file(), c.full_key(fmt::format("rings[{}]", i)));
      CaptureRing ring;
      ring.elevation_deg = r.number("elevation_deg", ring.elevation_deg, 5.0, 89.0);
      ring.views = r.integer("views", ring.views, 1, 360);
      r.finish();
      s.rings.push_back(ring);
    }
  } else {
    c.node("rings");
  }
  s.distance_mm = c.range("distance_mm", s.distance_mm, 50.0, 10000.0);
  s.aim_jitter_mm = c.number("aim_jitter_mm", s.aim_jitter_mm, 0.0, 200.0);
  s.roll_jitter_deg = c.number("roll_jitter_deg", s.roll_jitter_deg, 0.0, 45.0);
  s.stand_height_mm = c.number("stand_height_mm", s.stand_height_mm, 1.0, 500.0);
  s.stand_insert_mm = c.number("stand_insert_mm", s.stand_insert_mm, 0.0, 500.0);
  if (s.stand_insert_mm > s.stand_height_mm) c.fail("stand_insert_mm", "is deeper than the stand is high; make it at most stand_height_mm");
  if (const auto texture = c.path("table_texture")) s.table_texture = *texture;
  s.clutter_objects = c.integer("clutter_objects", s.clutter_objects, 0, 20);
  c.finish();
}

void read_sequence(MapReader c, SequenceSettings& s) {
  s.frames = c.integer("frames", s.frames, 2, 100000);
  s.fps = c.number("fps", s.fps, 1.0, 1000.0);
  s.mount = read_mount(c.map("mount"), s.mount);
  s.vibration_mm = c.number("vibration_mm", s.vibration_mm, 0.0, 20.0);
  s.vibration_deg = c.number("vibration_deg", s.vibration_deg, 0.0, 10.0);
  s.drilling_vibration_factor = c.number("drilling_vibration_factor", s.drilling_vibration_factor, 0.0, 10.0);
  s.approach_mm = c.range("approach_mm", s.approach_mm, 0.0, 5000.0);
  s.penetration = c.range("penetration", s.penetration, 0.0, 2.0);
  s.drilling_share = c.number("drilling_share", s.drilling_share, 0.0, 1.0);
  s.drill_pitch_down_deg = c.range("drill_pitch_down_deg", s.drill_pitch_down_deg, 0.0, 85.0);
  s.clutter_boxes = c.integer("clutter_boxes", s.clutter_boxes, 0, 50);
  c.finish();
}

}  // namespace

Recipe parse_recipe(const std::string& text, const std::filesystem::path& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("{}:{}: the recipe is not valid YAML ({}); fix the syntax there.", file.string(), e.mark.line + 1, e.msg));
  }
  if (!root.IsMap()) throw Error(fmt::format("{}: a recipe is a YAML map starting with `kind: classifier|capture|sequence`; see docs/formats/render-recipe.md.", file.string()));
  MapReader top(root, file, "");
  Recipe recipe;
  recipe.file = file;
  const int version = top.integer("format_version", 1, 1, 1);
  (void)version;
  const std::string kind = top.choice("kind", "", {"classifier", "capture", "sequence"});
  recipe.kind = kind == "capture" ? RecipeKind::capture : kind == "sequence" ? RecipeKind::sequence : RecipeKind::classifier;
  recipe.name = top.text("name", kind);
  recipe.seed = static_cast<std::uint64_t>(top.integer("seed", 1, 0, 2147483647));
  recipe.count = top.integer("count", recipe.count, 1, 100000000);

  const YAML::Node tools = top.node("tools");
  if (tools && tools.IsScalar() && tools.Scalar() == "all") {
    recipe.tools.clear();
  } else if (tools && tools.IsSequence() && tools.size() > 0) {
    for (const auto& t : tools) {
      if (!t.IsScalar() || !is_valid_tool_id(t.Scalar())) {
        top.fail_at(t, "tools", fmt::format("'{}' is not a tool id; list library ids (see `ttool library list`) or write `tools: all`",
                                            t.IsScalar() ? t.Scalar() : "a map"));
      }
      recipe.tools.push_back(t.Scalar());
    }
  } else if (tools && !tools.IsNull()) {
    top.fail("tools", "expected `all` or a list of tool ids");
  }

  MapReader camera = top.map("camera");
  recipe.camera = read_camera(camera, recipe.camera_source);
  camera.finish();

  MapReader output = top.map("output");
  if (output.has("crop")) {
    const auto v = output.numbers("crop", 4);
    recipe.output.crop = std::array<int, 4>{static_cast<int>(v[0]), static_cast<int>(v[1]), static_cast<int>(v[2]), static_cast<int>(v[3])};
    const auto& c = *recipe.output.crop;
    if (c[0] < 0 || c[1] < 0 || c[2] < 1 || c[3] < 1 || c[0] + c[2] > recipe.camera.width() || c[1] + c[3] > recipe.camera.height()) {
      output.fail("crop", fmt::format("[{}, {}, {}, {}] (x0, y0, width, height) does not lie inside the {}x{} camera; choose a rectangle within it",
                                      c[0], c[1], c[2], c[3], recipe.camera.width(), recipe.camera.height()));
    }
  } else {
    output.node("crop");
  }
  if (output.has("size")) {
    const auto v = output.numbers("size", 2);
    if (v[0] < 1 || v[1] < 1 || v[0] > 16384 || v[1] > 16384) output.fail("size", "width and height must be 1 to 16384 pixels");
    recipe.output.size = std::array<int, 2>{static_cast<int>(v[0]), static_cast<int>(v[1])};
  } else {
    output.node("size");
  }
  recipe.output.format = output.choice("format", "png", {"png", "jpg"});
  recipe.output.jpeg_quality = output.integer("jpeg_quality", 95, 1, 100);
  output.finish();

  MapReader render = top.map("render");
  recipe.render.samples_per_pixel = render.integer("samples_per_pixel", recipe.render.samples_per_pixel, 1, 65536);
  recipe.render.max_bounces = render.integer("max_bounces", recipe.render.max_bounces, 1, 64);
  recipe.render.max_indirect_luminance = static_cast<float>(render.number("max_indirect_luminance", 10.0, 0.0, 1e6));
  recipe.render.tone.exposure_stops = static_cast<float>(render.number("exposure_stops", 0.0, -20.0, 20.0));
  const std::string curve = render.choice("tone_curve", "filmic", {"filmic", "reinhard", "clip"});
  recipe.render.tone.curve = curve == "clip" ? ToneCurve::clip : curve == "reinhard" ? ToneCurve::reinhard : ToneCurve::filmic;
  render.finish();

  MapReader lighting = top.map("lighting");
  recipe.lighting.hdri_maps = files_in(lighting, "hdri_folder", {".hdr", ".exr"});
  recipe.lighting.procedural_probability = lighting.number("procedural_probability", recipe.lighting.procedural_probability, 0.0, 1.0);
  if (recipe.lighting.hdri_maps.empty()) recipe.lighting.procedural_probability = 1.0;
  recipe.lighting.intensity = lighting.range("intensity", recipe.lighting.intensity, 1e-6, 1e6);
  recipe.lighting.temperature_k = lighting.range("temperature_k", recipe.lighting.temperature_k, 1000.0, 40000.0);
  recipe.lighting.rotation_deg = lighting.range("rotation_deg", recipe.lighting.rotation_deg, -720.0, 720.0);
  lighting.finish();

  MapReader finish = top.map("tool_finish");
  recipe.finishes.bare_steel = finish.number("bare_steel", recipe.finishes.bare_steel, 0.0, 1e6);
  recipe.finishes.black_oxide = finish.number("black_oxide", recipe.finishes.black_oxide, 0.0, 1e6);
  recipe.finishes.chrome = finish.number("chrome", recipe.finishes.chrome, 0.0, 1e6);
  recipe.finishes.painted = finish.number("painted", recipe.finishes.painted, 0.0, 1e6);
  if (recipe.finishes.bare_steel + recipe.finishes.black_oxide + recipe.finishes.chrome + recipe.finishes.painted <= 0.0) {
    finish.fail("bare_steel", "all tool finish weights are 0; give at least one a positive weight");
  }
  finish.finish();

  MapReader split = top.map("split");
  recipe.split.validation_fraction = split.number("validation_fraction", recipe.split.validation_fraction, 0.0, 1.0);
  split.finish();

  MapReader writers = top.map("writers");
  recipe.writers.bop = writers.boolean("bop", true);
  recipe.writers.classify = writers.boolean("classify", recipe.kind == RecipeKind::classifier);
  recipe.writers.coco = writers.boolean("coco", true);
  writers.finish();

  // Only the section of the recipe's own kind is allowed: another kind's settings would be ignored.
  switch (recipe.kind) {
    case RecipeKind::classifier: read_classifier(top.map("classifier"), recipe.classifier); break;
    case RecipeKind::capture:
      if (!top.has("capture")) top.fail("capture", "a capture recipe needs a `capture:` section with at least `board: board.yaml`");
      read_capture(top.map("capture"), recipe.capture);
      break;
    case RecipeKind::sequence: read_sequence(top.map("sequence"), recipe.sequence); break;
  }
  top.finish();
  return recipe;
}

Recipe read_recipe(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw Error(fmt::format("the recipe {} does not exist; pass a file such as recipes/render/classifier.yaml.", path.string()));
  }
  return parse_recipe(read_file(path), path);
}

}  // namespace ttool::render
