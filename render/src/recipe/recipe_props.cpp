// Tool finishes, timber, floors, clutter (workshop and table) and the chuck: the things around the tool head.
#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "recipe_internal.hpp"
#include "ttool/render/shapes.hpp"

namespace ttool::render::recipe_detail {

namespace {

Rgb jitter_colour(const Rgb& base, double amount, RecipeRandom& rng) {
  Rgb c = base;
  const float brightness = static_cast<float>(1.0 + amount * (2.0 * rng.uniform() - 1.0));
  for (int i = 0; i < 3; ++i) c[i] *= brightness * static_cast<float>(1.0 + 0.3 * amount * (2.0 * rng.uniform() - 1.0));
  return c.min(0.95f).max(0.0f);
}

std::shared_ptr<const TriangleMesh> shared(TriangleMesh mesh) { return std::make_shared<const TriangleMesh>(std::move(mesh)); }

}  // namespace

MaterialDesc sample_tool_finish(const ToolFinishWeights& w, RecipeRandom& rng) {
  const double total = w.bare_steel + w.black_oxide + w.chrome + w.painted;
  const double u = rng.uniform() * total;
  const float r1 = static_cast<float>(rng.uniform());
  const float r2 = static_cast<float>(rng.uniform());
  const auto seed = static_cast<std::uint32_t>(rng.next_u64());
  if (u < w.bare_steel) return Conductor::steel(0.12f + 0.23f * r1, 0.5f + 0.4f * r2);
  if (u < w.bare_steel + w.black_oxide) {
    // Black-oxide (blued) bits: a thin dark conversion layer, rubbed off on the edges.
    PaintedMetal oxide;
    oxide.paint = Rgb(0.035f, 0.035f, 0.04f) * (0.8f + 0.5f * r1);
    oxide.roughness = 0.3f + 0.2f * r2;
    oxide.wear = 0.05f + 0.3f * static_cast<float>(rng.uniform());
    oxide.wear_scale_mm = 2.0f + 3.0f * static_cast<float>(rng.uniform());
    oxide.wear_seed = seed;
    oxide.bare_metal = Conductor::steel(0.3f, 0.6f);
    return oxide;
  }
  if (u < w.bare_steel + w.black_oxide + w.chrome) return Conductor::chrome(0.05f + 0.15f * r1, 0.3f + 0.4f * r2);
  static const Rgb paints[] = {{0.60f, 0.06f, 0.04f}, {0.80f, 0.35f, 0.03f}, {0.05f, 0.15f, 0.55f}, {0.75f, 0.60f, 0.05f}};
  PaintedMetal paint;
  paint.paint = jitter_colour(paints[rng.index(4)], 0.15, rng);
  paint.roughness = 0.15f + 0.25f * r1;
  paint.wear = 0.3f * r2;
  paint.wear_seed = seed;
  return paint;
}

FrameInstance single_tool_instance(const RecipeTool& tool, const Eigen::Isometry3d& camera_from_model) {
  FrameInstance instance;
  instance.tool_id = tool.id;
  instance.obj_id = tool.obj_id;
  instance.instance_id = 1;
  instance.camera_from_model = camera_from_model;
  return instance;
}

SceneObject tool_object(const RecipeTool& tool, const Eigen::Isometry3d& world_from_model, MaterialDesc material,
                        std::uint16_t instance_id) {
  SceneObject object;
  object.mesh = tool.mesh;
  object.world_from_model = world_from_model;
  object.material = std::move(material);
  object.instance_id = instance_id;
  object.normals = ShadingNormals::smooth;
  object.crease_angle_deg = 50.0f;
  return object;
}

SceneObject timber_beam(const Eigen::Vector3d& size_mm, const Eigen::Isometry3d& world_from_beam, RecipeRandom& rng) {
  SceneObject beam;
  beam.mesh = shared(make_box(size_mm));
  beam.world_from_model = world_from_beam;
  Diffuse wood;
  WoodGrain grain;
  // Spruce and pine glulam: pale earlywood, darker latewood rings.
  grain.earlywood = jitter_colour({0.80f, 0.64f, 0.44f}, 0.12, rng);
  grain.latewood = jitter_colour({0.58f, 0.40f, 0.22f}, 0.15, rng);
  grain.grain_direction = Eigen::Vector3d::UnitX();
  grain.pith_point_mm = Eigen::Vector3d(0.0, rng.uniform(-1.5, 1.5) * size_mm.y(), rng.uniform(-1.5, 1.5) * size_mm.z());
  grain.ring_spacing_mm = static_cast<float>(rng.uniform(2.0, 7.0));
  grain.ring_distortion = static_cast<float>(rng.uniform(0.2, 0.8));
  grain.streak_strength = static_cast<float>(rng.uniform(0.05, 0.2));
  grain.seed = static_cast<std::uint32_t>(rng.next_u64());
  wood.wood = grain;
  wood.specular = static_cast<float>(rng.uniform(0.25, 0.5));
  wood.roughness = static_cast<float>(rng.uniform(0.45, 0.75));
  beam.material = wood;
  return beam;
}

SceneObject workshop_floor(RecipeRandom& rng) {
  SceneObject floor;
  const double half = 30000.0;
  floor.mesh = shared(make_quad({-half, -half, 0.0}, {2.0 * half, 0.0, 0.0}, {0.0, 2.0 * half, 0.0}));
  Diffuse material;
  if (rng.chance(0.35)) {
    // OSB or plywood sheets on the floor, as in the TTool workshop.
    WoodGrain grain;
    grain.earlywood = jitter_colour({0.78f, 0.66f, 0.48f}, 0.1, rng);
    grain.latewood = jitter_colour({0.62f, 0.48f, 0.30f}, 0.1, rng);
    grain.pith_point_mm = Eigen::Vector3d(0.0, 0.0, -400.0);
    grain.ring_spacing_mm = static_cast<float>(rng.uniform(6.0, 14.0));
    grain.ring_distortion = 1.5f;
    grain.seed = static_cast<std::uint32_t>(rng.next_u64());
    material.wood = grain;
  } else {
    material.albedo = jitter_colour({0.32f, 0.31f, 0.29f}, 0.3, rng);
  }
  material.specular = 0.4f;
  material.roughness = static_cast<float>(rng.uniform(0.5, 0.9));
  floor.material = material;
  return floor;
}

void add_clutter(Scene& scene, int count, const Eigen::Vector2d& centre, double min_r, double max_r, RecipeRandom& rng) {
  for (int i = 0; i < count; ++i) {
    const double angle = rng.uniform(0.0, 2.0 * M_PI);
    const double r = rng.uniform(min_r, max_r);
    const Eigen::Vector3d size(rng.uniform(300.0, 2000.0), rng.uniform(200.0, 900.0), rng.uniform(150.0, 1200.0));
    const Eigen::Vector3d position(centre.x() + r * std::cos(angle), centre.y() + r * std::sin(angle), 0.5 * size.z());
    const Eigen::Isometry3d pose = Eigen::Translation3d(position) * Eigen::AngleAxisd(rng.uniform(0.0, M_PI), Eigen::Vector3d::UnitZ());
    const double kind = rng.uniform();
    if (kind < 0.5) {
      scene.objects.push_back(timber_beam(size, pose, rng));
      continue;
    }
    SceneObject box;
    box.mesh = shared(make_box(size));
    box.world_from_model = pose;
    if (kind < 0.8) {
      static const Rgb colours[] = {{0.55f, 0.08f, 0.05f}, {0.08f, 0.20f, 0.50f}, {0.45f, 0.45f, 0.45f}, {0.55f, 0.42f, 0.25f}, {0.10f, 0.10f, 0.10f}};
      Diffuse paint;
      paint.albedo = jitter_colour(colours[rng.index(5)], 0.2, rng);
      paint.specular = 0.5f;
      paint.roughness = static_cast<float>(rng.uniform(0.3, 0.8));
      box.material = paint;
    } else {
      PaintedMetal cabinet;
      cabinet.paint = jitter_colour({0.30f, 0.32f, 0.35f}, 0.3, rng);
      cabinet.wear = 0.1f;
      cabinet.wear_scale_mm = 40.0f;
      cabinet.wear_seed = static_cast<std::uint32_t>(rng.next_u64());
      box.material = cabinet;
    }
    scene.objects.push_back(box);
  }
}

void add_table_clutter(Scene& scene, int count, const Eigen::AlignedBox2d& page, double margin, const Eigen::Vector2d& centre,
                       double keep_out, RecipeRandom& rng) {
  static const Rgb colours[] = {{0.60f, 0.10f, 0.06f}, {0.10f, 0.25f, 0.60f}, {0.85f, 0.75f, 0.15f},
                                {0.15f, 0.45f, 0.20f}, {0.75f, 0.75f, 0.72f}, {0.12f, 0.12f, 0.12f}};
  std::vector<std::pair<Eigen::Vector2d, double>> placed;  // footprint circles
  for (int i = 0; i < count; ++i) {
    const bool cylinder = rng.uniform() < 0.5;
    const Eigen::Vector3d size(rng.uniform(15.0, 70.0), rng.uniform(15.0, 70.0), rng.uniform(8.0, 50.0));
    const double radius = cylinder ? 0.5 * size.x() : 0.5 * std::hypot(size.x(), size.y());
    // Every other object on the page itself, where it hides markers.
    const double grow = i % 2 == 0 ? 0.0 : margin;
    const Eigen::Vector2d lo = page.min() - Eigen::Vector2d(grow, grow), hi = page.max() + Eigen::Vector2d(grow, grow);
    for (int attempt = 0; attempt < 100; ++attempt) {
      const Eigen::Vector2d at(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()));
      bool free = (at - centre).norm() > keep_out + radius;
      for (const auto& [c, r] : placed) free = free && (at - c).norm() > r + radius + 5.0;
      if (!free) continue;
      placed.emplace_back(at, radius);
      SceneObject object;
      if (cylinder) {
        // make_cylinder runs along +z; turned over, it stands on the table.
        object.mesh = shared(make_cylinder(radius, size.z(), 48));
        object.world_from_model = Eigen::Translation3d(at.x(), at.y(), 0.0) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
      } else {
        object.mesh = shared(make_box(size));
        object.world_from_model = Eigen::Translation3d(at.x(), at.y(), -0.5 * size.z()) *
                                  Eigen::AngleAxisd(rng.uniform(0.0, M_PI), Eigen::Vector3d::UnitZ());
      }
      Diffuse paint;
      paint.albedo = jitter_colour(colours[rng.index(6)], 0.15, rng);
      paint.specular = 0.4f;
      paint.roughness = static_cast<float>(rng.uniform(0.3, 0.8));
      object.material = paint;
      scene.objects.push_back(object);
      break;
    }
  }
}

bool is_drill_bit(const RecipeTool& tool) {
  const std::string& t = tool.typology;
  return !tool.is_disc() && t.size() >= 4 && t.compare(t.size() - 4, 4, "_bit") == 0;
}

double chuck_grip_mm(const RecipeTool& tool) {
  if (!is_drill_bit(tool)) return 0.0;
  // A keyless chuck grips about 30 mm of shank.
  return std::min(30.0, 0.25 * tool.bounds.max().z());
}

void add_chuck(Scene& scene, const RecipeTool& tool, const Eigen::Isometry3d& world_from_model) {
  const double grip = chuck_grip_mm(tool);
  if (grip <= 0.0) return;
  // The chuck's body reaches back towards the drill.
  const double radius = 21.0;
  SceneObject chuck;
  chuck.mesh = shared(make_cylinder(radius, 90.0 + grip, 48));
  chuck.world_from_model = world_from_model * Eigen::Translation3d(0.0, 0.0, -90.0);
  PaintedMetal black;
  black.paint = Rgb(0.025f, 0.025f, 0.028f);
  black.roughness = 0.45f;
  black.wear = 0.05f;
  chuck.material = black;
  chuck.normals = ShadingNormals::smooth;
  scene.objects.push_back(chuck);
}

Eigen::Matrix3d small_rotation_deg(const Eigen::Vector3d& v) {
  const double angle = v.norm() * M_PI / 180.0;
  if (angle <= 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, v.normalized()).toRotationMatrix();
}

Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(up);
  if (x.norm() < 1e-9) x = z.unitOrthogonal();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() << x, y, z;
  pose.translation() = eye;
  return pose;
}

Eigen::Isometry3d camera_from_mounted_tool(const ToolMount& mount, const RecipeTool& tool, RecipeRandom& rng) {
  // One draw either way, so listing a typology as fixed leaves every other tool's images as they were.
  const double spin = rng.uniform(mount.holds_fixed(tool.typology) ? mount.fixed_roll_deg : mount.spin_deg) * M_PI / 180.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  if (tool.is_disc()) {
    pose.translation() = mount.disc_centre_mm;
    // Ry(90° − yaw) takes the arbor (+z) to (cos yaw, 0, sin yaw).
    pose.linear() = (Eigen::AngleAxisd(M_PI / 2.0 - mount.disc_arbor_yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(spin, Eigen::Vector3d::UnitZ()))
                        .toRotationMatrix();
  } else {
    pose.translation() = mount.chuck_mm;
    // Rx(+pitch) turns the tool axis from +z up the image (towards −y).
    pose.linear() = (Eigen::AngleAxisd(mount.axis_yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(mount.axis_pitch_deg * M_PI / 180.0, Eigen::Vector3d::UnitX()) *
                     Eigen::AngleAxisd(spin, Eigen::Vector3d::UnitZ()))
                        .toRotationMatrix();
  }
  pose.translation() += mount.jitter_mm * rng.normal3();
  pose.linear() = small_rotation_deg(mount.jitter_deg * rng.normal3()) * pose.linear();
  return pose;
}

}  // namespace ttool::render::recipe_detail

namespace ttool::render {

bool ToolMount::holds_fixed(const std::string& typology) const {
  return std::find(fixed_typologies.begin(), fixed_typologies.end(), typology) != fixed_typologies.end();
}

}  // namespace ttool::render
