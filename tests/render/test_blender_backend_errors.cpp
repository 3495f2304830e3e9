// What the Blender backend says when Blender is missing, and what it keeps when Blender dies
// in the middle of a batch (a wrapper script makes Cycles exit during the second image).
#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <optional>
#include <string>

#include "../core/test_library_fixtures.hpp"
#include "test_data.hpp"
#include "ttool/core/library.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"
#include "ttool/render/blender_backend.hpp"
#include "ttool/render/blender_export.hpp"
#include "ttool/render/blender_recipe.hpp"
#include "ttool/render/dataset_writer.hpp"
#include "ttool/render/recipe.hpp"
#include "ttool/render/shapes.hpp"

namespace tr = ttool::render;

namespace {

// Sets an environment variable for the life of the object, then restores it.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_) setenv(name_, old_->c_str(), 1);
    else unsetenv(name_);
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

bool blender_available() {
  try {
    tr::find_blender();
    return true;
  } catch (const ttool::Error&) {
    return false;
  }
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ttool::Error& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST(BlenderBackendErrors, MissingBlenderSaysHowToInstall) {
  const auto dir = ttool::test::scratch_dir("blender_missing");
  ScopedEnv path("PATH", dir.string());
  unsetenv("TTOOL_BLENDER");
  const std::string message = error_of([] { tr::find_blender(); });
  EXPECT_NE(message.find("apt-get install blender"), std::string::npos) << message;
  EXPECT_NE(message.find("TTOOL_BLENDER"), std::string::npos) << message;
  ScopedEnv blender("TTOOL_BLENDER", (dir / "no_such_blender").string());
  tr::BlenderRenderRequest request;
  request.name = "x";
  tr::BlenderBatchOptions options;
  options.work_dir = dir / "work";
  const std::string from_batch = error_of([&] { tr::render_with_blender({request}, options, [](auto, auto&&) {}); });
  EXPECT_NE(from_batch.find("TTOOL_BLENDER"), std::string::npos) << from_batch;
  EXPECT_FALSE(std::filesystem::exists(options.work_dir)) << "nothing is written before Blender is found";
}

TEST(BlenderBackendErrors, CrashNamesTheImageAndKeepsFinishedOnes) {
  if (!blender_available()) GTEST_SKIP() << "Blender not found: install it (apt-get install blender) or set TTOOL_BLENDER";
  const auto dir = ttool::test::scratch_dir("blender_crash");
  // Each image is 3 renders here (colour, labels, one full silhouette): Blender exits after the
  // 5th, the label render of the second image, as a crash would.
  const std::string real_script = tr::cycles_script_path().string();
  ttool::write_file_atomic(dir / "crash_in_second_image.py",
                           "import bpy, os, runpy\n"
                           "renders = [0]\n"
                           "@bpy.app.handlers.persistent\n"  // survives read_factory_settings
                           "def count(*args):\n"
                           "    renders[0] += 1\n"
                           "    if renders[0] == 5:\n"
                           "        os._exit(7)\n"
                           "bpy.app.handlers.render_post.append(count)\n"
                           "runpy.run_path('" + real_script + "', run_name='__main__')\n");
  ScopedEnv script("TTOOL_CYCLES_SCRIPT", (dir / "crash_in_second_image.py").string());

  const std::string text =
      "kind: classifier\nname: crash\nseed: 3\ncount: 3\n"
      "camera:\n  inline: {model: pinhole, width: 320, height: 320, fx: 250, fy: 250, cx: 159.5, cy: 159.5}\n"
      "output: {size: [48, 48]}\nrender: {samples_per_pixel: 1, max_bounces: 1}\n"
      "classifier: {images_per_scene: 3}\nwriters: {bop: true, classify: false, coco: false}\n";
  const tr::Recipe recipe = tr::parse_recipe(text, ttool::test::source_dir() / "recipes" / "render" / "crash.yaml");
  tr::RecipeInputs inputs;
  tr::RecipeTool tool;
  tool.id = "rod";
  tool.typology = "twist_drill_bit";
  tool.obj_id = 1;
  ttool::TriangleMesh mesh = ttool::test::cylinder_mesh(5.0, 150.0, 16, 2);
  for (const auto& v : mesh.vertices) tool.bounds.extend(v);
  tool.mesh = std::make_shared<const ttool::TriangleMesh>(std::move(mesh));
  inputs.tools.push_back(tool);

  {
    ttool::ToolLibrary library = ttool::ToolLibrary::create_or_open(dir / "lib");
    library.add(ttool::test::drill_entry("rod", *tool.mesh, 10.0, 150.0), *tool.mesh);
  }
  tr::DatasetInfo info;
  info.out_dir = dir / "out";
  info.library_root = dir / "lib";
  info.recipe_name = recipe.name;
  info.tool_ids = {"rod"};
  info.write_classify = false;
  info.write_coco = false;
  const tr::DatasetWriter writer(info);
  tr::BlenderRecipeOptions options;
  options.work_dir = dir / "work";
  options.threads = 1;
  const std::string message = error_of([&] {
    tr::render_recipe_frames_blender(recipe, inputs, {0, 1, 2}, options,
                                     [&](const tr::DatasetFrame& frame) { writer.write_frame(frame); });
  });
  EXPECT_NE(message.find("image 1 (scene 0, image 1)"), std::string::npos) << message;
  EXPECT_NE(message.find("--resume"), std::string::npos) << message;
  EXPECT_NE(message.find("blender.log"), std::string::npos) << message;
  EXPECT_TRUE(writer.has_frame(0, 0)) << "the image finished before the crash is written";
  EXPECT_FALSE(writer.has_frame(0, 1));
  EXPECT_FALSE(writer.has_frame(0, 2));
}
