// The Blender scene export (blender_export.hpp): camera and material mapping, the job files, and
// (when Blender is installed) a Cycles render whose geometry lands where ours does.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "test_data.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"
#include "ttool/render/blender_export.hpp"
#include "ttool/render/microfacet.hpp"
#include "ttool/render/render.hpp"
#include "ttool/render/shapes.hpp"

namespace tr = ttool::render;

namespace {

bool blender_available() {
  try {
    tr::find_blender();
    return true;
  } catch (const ttool::Error&) {
    return false;
  }
}

// Luminance-weighted centroid of an RGB image, in OpenCV pixel coordinates (centres at integers).
Eigen::Vector2d centroid(const std::vector<float>& rgb, int width, int height) {
  double sum = 0.0, sx = 0.0, sy = 0.0;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
      const double l = tr::luminance(tr::Rgb(rgb[i], rgb[i + 1], rgb[i + 2]));
      sum += l;
      sx += l * x;
      sy += l * y;
    }
  }
  return {sx / sum, sy / sum};
}

// Two glowing spheres, one off-centre, in front of an almost black environment.
tr::Scene glowing_spheres() {
  tr::Scene scene;
  auto dark = std::make_shared<tr::Image>(16, 8);
  std::fill(dark->rgb.begin(), dark->rgb.end(), 1e-4f);
  scene.environment.image = dark;
  const auto sphere = std::make_shared<const ttool::TriangleMesh>(tr::make_sphere(6.0, 48, 24));
  for (const Eigen::Vector3d& at : {Eigen::Vector3d(-30.0, 12.0, 300.0), Eigen::Vector3d(55.0, -35.0, 260.0)}) {
    tr::SceneObject object;
    object.mesh = sphere;
    object.world_from_model = Eigen::Translation3d(at);
    object.material = tr::Emitter{tr::Rgb(2.0f, 2.0f, 2.0f), true};
    object.instance_id = static_cast<std::uint16_t>(scene.objects.size() + 1);
    scene.objects.push_back(object);
  }
  return scene;
}

}  // namespace

TEST(BlenderExport, PinholeCameraMapsToLensShiftAndBlenderAxes) {
  const auto camera = ttool::Camera::pinhole(640, 480, 500.0, 500.0, 300.0, 250.0);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(10.0, 20.0, 30.0);
  const tr::BlenderCamera b = tr::blender_camera(camera, pose);
  EXPECT_NEAR(b.lens_mm, 500.0 * 36.0 / 640.0, 1e-12);
  // Principal point 19.5 px left of Blender's image centre (320 − 300.5), 10.5 px below (250.5 − 240).
  EXPECT_NEAR(b.shift_x, 19.5 / 640.0, 1e-12);
  EXPECT_NEAR(b.shift_y, 10.5 / 640.0, 1e-12);
  // OpenCV's forward (+z) is Blender's −z; OpenCV's down (+y) is Blender's −y.
  const Eigen::Vector3d blender_z = b.matrix_world.block<3, 1>(0, 2);
  const Eigen::Vector3d blender_y = b.matrix_world.block<3, 1>(0, 1);
  const Eigen::Vector3d origin = b.matrix_world.block<3, 1>(0, 3);
  EXPECT_LT((blender_z - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
  EXPECT_LT((blender_y - Eigen::Vector3d(0, -1, 0)).norm(), 1e-12);
  EXPECT_LT((origin - Eigen::Vector3d(10, 20, 30)).norm(), 1e-12);
  EXPECT_THROW(tr::blender_camera(ttool::Camera::fisheye(64, 64, 30, 30, 32, 32, {0, 0, 0, 0}), pose), ttool::Error);
}

TEST(BlenderExport, ConductorBecomesMetallicPrincipledWithItsNormalReflectance) {
  const tr::Conductor steel = tr::Conductor::steel(0.3f, 0.7f);
  const nlohmann::json m = tr::blender_material(steel);
  EXPECT_EQ(m.at("shader"), "principled");
  EXPECT_EQ(m.at("metallic"), 1.0);
  EXPECT_EQ(m.at("tangent"), "brush");
  EXPECT_DOUBLE_EQ(m.at("anisotropic_rotation").get<double>(), 0.25);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(m.at("base_color")[c].get<double>(), tr::fresnel_conductor(1.0f, steel.eta[c], steel.k[c]), 1e-6);
  }
  EXPECT_NEAR(m.at("base_color")[0].get<double>(), 0.531, 1e-3);
  tr::Diffuse lambert;
  lambert.specular = 0.0f;
  EXPECT_EQ(tr::blender_material(lambert).at("shader"), "diffuse");
  tr::Diffuse wood;
  wood.wood = tr::WoodGrain{};
  EXPECT_FALSE(tr::blender_material(wood).at("approximations").empty());
}

TEST(BlenderExport, JobFilesAreCompleteAndIdenticalWhenWrittenTwice) {
  tr::BlenderJob job;
  tr::BlenderSceneJob scene_job;
  scene_job.scene = glowing_spheres();
  tr::SceneObject bar;
  bar.mesh = std::make_shared<const ttool::TriangleMesh>(tr::make_cylinder(3.0, 40.0, 24));
  bar.material = tr::Conductor::chrome(0.2f, 0.5f);
  bar.normals = tr::ShadingNormals::smooth;
  scene_job.scene.objects.push_back(bar);
  tr::BlenderFrame frame;
  frame.name = "frame_000";
  scene_job.frames.push_back(frame);
  job.scenes.push_back(scene_job);
  const auto dir = ttool::test::scratch_dir("blender_job");
  const auto path = tr::write_blender_job(job, dir / "a");
  tr::write_blender_job(job, dir / "b");
  const std::string text = ttool::read_file(path);
  const nlohmann::json parsed = nlohmann::json::parse(text);
  EXPECT_EQ(parsed.at("format"), "ttool-blender-job");
  const auto& scene = parsed.at("scenes")[0];
  ASSERT_EQ(scene.at("objects").size(), 3u);
  EXPECT_TRUE(std::filesystem::exists(dir / "a" / "env_s0.exr"));
  for (const auto& object : scene.at("objects")) {
    const std::string mesh = object.at("mesh");
    EXPECT_EQ(ttool::read_file(dir / "a" / mesh), ttool::read_file(dir / "b" / mesh));
    EXPECT_EQ(ttool::read_file(dir / "a" / object.at("brush").get<std::string>()),
              ttool::read_file(dir / "b" / object.at("brush").get<std::string>()));
  }
  // The smooth cylinder carries one normal per face corner.
  const std::string obj = ttool::read_file(dir / "a" / scene.at("objects")[2].at("mesh").get<std::string>());
  std::size_t vn = 0, f = 0;
  for (std::size_t at = 0; (at = obj.find('\n', at)) != std::string::npos; ++at) {
    vn += obj.compare(at + 1, 3, "vn ") == 0;
    f += obj.compare(at + 1, 2, "f ") == 0;
  }
  EXPECT_EQ(vn, 3 * f);
  EXPECT_EQ(f, bar.mesh->faces.size());
  // Only the file paths inside differ between the two directories.
  std::string other = ttool::read_file(dir / "b" / "job.json");
  const std::string a = (dir / "a").string(), b = (dir / "b").string();
  for (std::size_t at = 0; (at = other.find(b, at)) != std::string::npos; at += a.size()) other.replace(at, b.size(), a);
  EXPECT_EQ(text, other);
  frame.name = "../escape";
  job.scenes[0].frames = {frame};
  EXPECT_THROW(tr::write_blender_job(job, dir / "c"), ttool::Error);
}

TEST(BlenderExport, CyclesRenderPutsGeometryWhereOursDoes) {
  if (!blender_available()) GTEST_SKIP() << "Blender is not installed";
  const auto camera = ttool::Camera::pinhole(96, 72, 110.0, 110.0, 50.3, 33.2);
  tr::Scene scene = glowing_spheres();
  tr::RenderOptions options;
  options.samples_per_pixel = 16;
  options.max_bounces = 2;
  const tr::RenderOutput ours = tr::render_image(scene, camera, 1, options);

  tr::BlenderJob job;
  job.scenes.push_back({scene, options, {}});
  tr::BlenderFrame frame;
  frame.name = "spheres";
  frame.camera = camera;
  frame.samples_per_pixel = 16;
  job.scenes[0].frames.push_back(frame);
  const auto dir = ttool::test::scratch_dir("blender_render");
  const tr::BlenderRunReport report = tr::run_blender(tr::write_blender_job(job, dir / "job"), dir / "out");
  ASSERT_EQ(report.frames.size(), 1u);
  EXPECT_GT(report.startup_seconds, 0.0);
  const auto cycles = tr::load_image(report.frames[0].image);
  ASSERT_EQ(cycles->width, 96);
  ASSERT_EQ(cycles->height, 72);
  // Each sphere's light centroid, in the half of the image that holds it.
  for (const bool left : {true, false}) {
    std::vector<float> a = ours.rgb, b = cycles->rgb;
    for (int y = 0; y < 72; ++y) {
      for (int x = 0; x < 96; ++x) {
        if ((x < 48) == left) continue;
        for (int c = 0; c < 3; ++c) a[(y * 96 + x) * 3 + c] = b[(y * 96 + x) * 3 + c] = 0.0f;
      }
    }
    const Eigen::Vector2d ca = centroid(a, 96, 72), cb = centroid(b, 96, 72);
    EXPECT_LT((ca - cb).norm(), 0.05) << "ours " << ca.transpose() << ", Cycles " << cb.transpose();
    std::cout << "light centroid, " << (left ? "left" : "right") << " sphere: ours " << ca.transpose() << ", Cycles "
              << cb.transpose() << ", apart " << (ca - cb).norm() << " px\n";
  }
  double sum_ours = 0.0, sum_cycles = 0.0;
  for (std::size_t i = 0; i < ours.rgb.size(); ++i) {
    sum_ours += ours.rgb[i];
    sum_cycles += cycles->rgb[i];
  }
  EXPECT_NEAR(sum_cycles / sum_ours, 1.0, 0.02);
  std::cout << "total light, Cycles / ours: " << sum_cycles / sum_ours << "\n";
}
