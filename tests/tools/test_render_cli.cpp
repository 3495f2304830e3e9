// `ttool render` end to end: every recipe with every catalogue tool, shards, --resume after
// SIGKILL, thread counts, and recipe errors. Tiny images and 1–2 spp keep it fast.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "run_command.hpp"
#include "test_data.hpp"
#include "ttool/core/atomic_file.hpp"

namespace fs = std::filesystem;
using ttool::test::run_command;

namespace {

const fs::path kSource = ttool::test::source_dir();

std::string quote(const fs::path& p) { return "'" + p.string() + "'"; }

// One catalogue library for the whole suite (add-toolset takes about 2 s).
const fs::path& catalogue_library() {
  static const fs::path library = [] {
    // Named after the first test that asks (ctest runs tests in parallel processes).
    const fs::path dir = ttool::test::scratch_dir("catalogue");
    const auto r = run_command(std::string(TTOOL_EXE) + " library add-toolset " +
                               quote(kSource / "recipes" / "toolsets" / "ttool-paper.yaml") + " --no-tracker-model --library " + quote(dir / "lib") + " 2>&1");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return dir / "lib";
  }();
  return library;
}

const char* kTtoolCamera =
    "camera:\n"
    "  inline: {model: radtan, width: 1280, height: 720, fx: 561.797, fy: 561.460, cx: 643.494, cy: 344.306,\n"
    "           distortion: [-0.247763, 0.0745897, 0.000200104, 0.000234762, -0.0105101]}\n";

fs::path write_recipe(const fs::path& dir, const std::string& name, const std::string& text) {
  fs::create_directories(dir);
  const fs::path path = dir / name;
  ttool::write_file_atomic(path, text);
  return path;
}

fs::path classifier_recipe(const fs::path& dir) {
  return write_recipe(dir, "classifier.yaml",
                      std::string("kind: classifier\nseed: 11\ncount: 6\ntools: [twist_drill_bit_32_165, spade_drill_bit_25_150]\n") + kTtoolCamera +
                          "output: {crop: [280, 0, 720, 720], size: [64, 64], format: jpg}\n"
                          "render: {samples_per_pixel: 1, max_bounces: 3}\n"
                          "classifier: {images_per_scene: 2, clutter_boxes: 1}\n");
}

std::string render_cmd(const fs::path& recipe, const fs::path& out, const std::string& extra) {
  return std::string(TTOOL_EXE) + " render --recipe " + quote(recipe) + " --library " + quote(catalogue_library()) +
         " --out " + quote(out) + " " + extra + " 2>&1";
}

// Every file under `root` (relative path → bytes), without the lock file.
std::map<std::string, std::string> tree(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file()) continue;
    const std::string rel = fs::relative(entry.path(), root).string();
    if (rel == ".lock") continue;
    files[rel] = ttool::read_file(entry.path());
  }
  return files;
}

// Names of the files that differ between two trees (or exist in one only).
std::vector<std::string> differences(const std::map<std::string, std::string>& a, const std::map<std::string, std::string>& b) {
  std::vector<std::string> out;
  for (const auto& [name, bytes] : a) {
    auto it = b.find(name);
    if (it == b.end() || it->second != bytes) out.push_back(name);
  }
  for (const auto& [name, bytes] : b) {
    if (!a.count(name)) out.push_back(name + " (only in the second)");
  }
  return out;
}

std::vector<nlohmann::json> records(const fs::path& out) {
  std::vector<nlohmann::json> all;
  std::set<fs::path> paths;
  for (const auto& entry : fs::recursive_directory_iterator(out / "records")) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && name.size() > 5 && name.substr(name.size() - 5) == ".json" && name[0] != '.') paths.insert(entry.path());
  }
  for (const auto& p : paths) all.push_back(nlohmann::json::parse(ttool::read_file(p)));
  return all;
}

}  // namespace

TEST(RenderCli, ShardUnionAndThreadCountsGiveTheSameFiles) {
  const fs::path dir = ttool::test::scratch_dir("shards");
  const fs::path recipe = classifier_recipe(dir);
  const auto single = run_command(render_cmd(recipe, dir / "single", "--threads 2"));
  ASSERT_EQ(single.exit_code, 0) << single.output;
  EXPECT_NE(single.output.find("images/s"), std::string::npos) << single.output;
  for (const char* shard : {"1/3", "2/3", "3/3"}) {
    const auto r = run_command(render_cmd(recipe, dir / "sharded", std::string("--threads 1 --shard ") + shard));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  const auto a = tree(dir / "single");
  const auto b = tree(dir / "sharded");
  EXPECT_EQ(records(dir / "single").size(), 6u);
  EXPECT_GT(a.size(), 40u);
  EXPECT_TRUE(differences(a, b).empty()) << differences(a, b).front();
  // One shard alone holds only its own frames: shards never overlap.
  const auto part = run_command(render_cmd(recipe, dir / "part", "--shard 2/3"));
  ASSERT_EQ(part.exit_code, 0) << part.output;
  const auto part_records = records(dir / "part");
  ASSERT_EQ(part_records.size(), 2u);
  EXPECT_EQ(part_records[0]["scene_id"], 1);  // images 2 and 3: scene 1
  // A different seed gives different images.
  const auto reseeded = run_command(render_cmd(recipe, dir / "reseeded", "--seed 12 --count 1"));
  ASSERT_EQ(reseeded.exit_code, 0) << reseeded.output;
  const std::string first = records(dir / "single")[0]["rgb_file"];
  const std::string reseeded_first = records(dir / "reseeded")[0]["rgb_file"];  // the split may differ
  EXPECT_NE(ttool::read_file(dir / "reseeded" / reseeded_first), a.at(first));
}

TEST(RenderCli, ResumeAfterSigkillGivesIdenticalFiles) {
  const fs::path dir = ttool::test::scratch_dir("resume");
  const fs::path recipe = write_recipe(dir, "classifier.yaml",
                                       std::string("kind: classifier\nseed: 4\ncount: 10\ntools: [twist_drill_bit_32_165, circular_saw_blade_makita_190]\n") + kTtoolCamera +
                                           "output: {crop: [280, 0, 720, 720], size: [96, 96], format: png}\n"
                                           "render: {samples_per_pixel: 4, max_bounces: 4}\n");
  const auto reference = run_command(render_cmd(recipe, dir / "reference", "--threads 1"));
  ASSERT_EQ(reference.exit_code, 0) << reference.output;

  const fs::path out = dir / "killed";
  const std::string line = std::string(TTOOL_EXE) + " render --recipe " + quote(recipe) + " --library " +
                           quote(catalogue_library()) + " --out " + quote(out) + " --threads 1 > /dev/null 2>&1";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    execl("/bin/sh", "sh", "-c", ("exec " + line).c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill it once some but not all frames are complete.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  std::size_t done = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    done = fs::exists(out / "records") ? records(out).size() : 0;
    if (done >= 3) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the render finished before it could be killed";
  const std::size_t before = records(out).size();
  EXPECT_GE(before, 3u);
  EXPECT_LT(before, 10u);

  const auto resumed = run_command(render_cmd(recipe, out, "--resume --threads 2"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find(std::to_string(10 - before) + " to render"), std::string::npos) << resumed.output;
  const auto diff = differences(tree(dir / "reference"), tree(out));
  EXPECT_TRUE(diff.empty()) << diff.size() << " files differ, e.g. " << diff.front();
}

// A resumed run must not finish a folder with another recipe's images: an edited recipe or another
// seed is refused, and the folder is left as it was.
TEST(RenderCli, ResumeRefusesAFolderRenderedFromAnotherRecipe) {
  const fs::path dir = ttool::test::scratch_dir("resume_other_recipe");
  const fs::path recipe = classifier_recipe(dir);
  const fs::path out = dir / "out";
  ASSERT_EQ(run_command(render_cmd(recipe, out, "--count 2")).exit_code, 0);
  const auto same = run_command(render_cmd(recipe, out, "--count 3 --resume"));
  EXPECT_EQ(same.exit_code, 0) << same.output;
  EXPECT_NE(same.output.find("1 to render"), std::string::npos) << same.output;
  const auto before = tree(out);

  const auto reseeded = run_command(render_cmd(recipe, out, "--count 4 --resume --seed 12"));
  EXPECT_NE(reseeded.exit_code, 0) << reseeded.output;
  EXPECT_NE(reseeded.output.find("another recipe or seed"), std::string::npos) << reseeded.output;
  std::string text = ttool::read_file(recipe);
  text.replace(text.find("clutter_boxes: 1"), 16, "clutter_boxes: 2");
  ttool::write_file_atomic(recipe, text);
  const auto edited = run_command(render_cmd(recipe, out, "--count 4 --resume"));
  EXPECT_NE(edited.exit_code, 0) << edited.output;
  EXPECT_NE(edited.output.find(out.string()), std::string::npos) << edited.output;
  EXPECT_EQ(records(out).size(), 3u) << "a refused resume rendered images";
  const auto diff = differences(before, tree(out));
  EXPECT_TRUE(diff.empty()) << diff.size() << " files changed, e.g. " << diff.front();
  EXPECT_EQ(run_command(render_cmd(recipe, out, "--count 2")).exit_code, 0) << "without --resume the folder is rendered again";
}

// One render of each recipe kind with every catalogue tool; every frame shows its tool.
TEST(RenderCli, EveryRecipeRendersEveryCatalogueTool) {
  const fs::path dir = ttool::test::scratch_dir("every_tool");
  fs::copy_file(kSource / "recipes" / "render" / "board.yaml", dir / "board.yaml");
  const std::string common = std::string("tools: all\nseed: 3\n") + kTtoolCamera + "render: {samples_per_pixel: 1, max_bounces: 3}\n";
  const std::vector<std::pair<std::string, std::string>> recipes = {
      {"classifier", "kind: classifier\ncount: 11\noutput: {size: [96, 54]}\nclassifier: {clutter_boxes: 0}\n"},
      {"capture", "kind: capture\ncount: 11\noutput: {size: [96, 54]}\ncapture:\n  board: board.yaml\n  rings: [{elevation_deg: 35, views: 1}]\n"},
      {"sequence", "kind: sequence\ncount: 22\noutput: {size: [96, 54]}\nsequence: {frames: 2, clutter_boxes: 0, penetration: [0.2, 0.2]}\n"},
  };
  std::set<std::string> catalogue;
  for (const auto& entry : fs::directory_iterator(catalogue_library())) {
    if (entry.is_directory() && entry.path().filename().string()[0] != '.') catalogue.insert(entry.path().filename().string());
  }
  ASSERT_EQ(catalogue.size(), 11u);
  for (const auto& [kind, body] : recipes) {
    const fs::path recipe = write_recipe(dir, kind + ".yaml", body + common);
    const fs::path out = dir / ("out_" + kind);
    const auto r = run_command(render_cmd(recipe, out, ""));
    ASSERT_EQ(r.exit_code, 0) << kind << ": " << r.output;
    std::map<std::string, int> visible_frames;
    for (const auto& record : records(out)) {
      const std::string tool = record["tool_ids"][0];
      if (record["scene_gt_info"][0]["px_count_visib"].get<int>() > 0) ++visible_frames[tool];
    }
    for (const auto& tool : catalogue) EXPECT_GE(visible_frames[tool], 1) << kind << " never shows " << tool;
    EXPECT_TRUE(fs::exists(out / "mosaic.jpg")) << kind;
  }
  // The capture's photo sets: photos, ground-truth cameras, the board.
  const fs::path scene = dir / "out_capture" / "capture" / "000010";
  EXPECT_TRUE(fs::exists(scene / "images" / "000000.jpg"));
  EXPECT_TRUE(fs::exists(scene / "board.yaml"));
  const std::string images = ttool::read_file(scene / "sparse_gt" / "images.txt");
  EXPECT_NE(images.find("000000.jpg"), std::string::npos) << images;
  EXPECT_TRUE(fs::exists(scene / "sparse_gt" / "cameras.txt"));
}

TEST(RenderCli, WrongRecipeKeyOrOptionFailsWithOneSentence) {
  const fs::path dir = ttool::test::scratch_dir("errors");
  const fs::path recipe = write_recipe(dir, "bad.yaml", std::string("kind: classifier\n") + kTtoolCamera + "render:\n  spp: 4\n");
  const auto r = run_command(render_cmd(recipe, dir / "out", ""));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("bad.yaml:6: unknown key 'render.spp'"), std::string::npos) << r.output;
  const auto shard = run_command(render_cmd(classifier_recipe(dir), dir / "out", "--shard 4/3"));
  EXPECT_EQ(shard.exit_code, 1);
  EXPECT_NE(shard.output.find("--shard '4/3'"), std::string::npos) << shard.output;
  // A misspelt typology in mount.fixed_typologies would leave a bar turning unnoticed.
  const fs::path typo = write_recipe(dir, "typo.yaml", std::string("kind: classifier\ntools: [chain_saw_blade_f_250]\n") + kTtoolCamera +
                                                          "classifier: {mount: {fixed_typologies: [chainsaw_blade]}}\n");
  const auto fixed = run_command(render_cmd(typo, dir / "typo_out", "--count 1"));
  EXPECT_EQ(fixed.exit_code, 1);
  EXPECT_NE(fixed.output.find("'chainsaw_blade' in mount.fixed_typologies"), std::string::npos) << fixed.output;
  EXPECT_NE(fixed.output.find("chain_saw_blade, chain_swordsaw_blade"), std::string::npos) << fixed.output;
  EXPECT_FALSE(fs::exists(dir / "typo_out" / "records")) << "a refused recipe rendered images";
}
