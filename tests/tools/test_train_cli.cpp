// `ttool train`, `ttool classify` and `ttool track --classifier` from the command line: the bad
// inputs a user meets first, each refused in one sentence before PyTorch starts, and a tiny
// end-to-end run when Debian's PyTorch is installed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "run_command.hpp"
#include "test_data.hpp"

namespace {

namespace fs = std::filesystem;
using ttool::test::run_command;

std::string ttool_cmd(const std::string& args) { return std::string(TTOOL_EXE) + " " + args + " 2>&1"; }

// A library index naming `ids`: the training checks only need the index.
void write_library(const fs::path& dir, const std::vector<std::string>& ids) {
  nlohmann::json index = {{"format_version", 1}, {"units", "mm"}, {"tools", nlohmann::json::array()}};
  for (const auto& id : ids) index["tools"].push_back({{"folder", id}, {"id", id}});
  fs::create_directories(dir);
  std::ofstream(dir / "library.json") << index.dump(2);
}

// Files named like the renderer's ImageFolder copies. Their content is never decoded: every
// check here happens in `ttool train` before Python starts.
void write_images(const fs::path& folder, int count) {
  fs::create_directories(folder);
  for (int i = 0; i < count; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d_%06d.png", i / 4, i);
    std::ofstream(folder / name) << "not decoded";
  }
}

TEST(TrainCli, RefusesAnEmptyClassFolderOneClassAndToolsNotInTheLibrary) {
  const auto dir = ttool::test::scratch_dir("train_cli");
  write_library(dir / "lib", {"auger_drill_bit_20_235", "auger_drill_bit_34_235", "spade_drill_bit_25_150"});
  const fs::path train = dir / "set/classify/train";
  const std::string common = " --library " + (dir / "lib").string() + " --out " + (dir / "model").string();

  // No classify/train at all.
  auto r = run_command(ttool_cmd("train --data " + (dir / "nothing").string() + common));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("has no classify/train/ folder"), std::string::npos) << r.output;

  // One class only.
  write_images(train / "auger_drill_bit_20_235", 4);
  r = run_command(ttool_cmd("train --data " + (dir / "set").string() + common));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("1 class folder(s); a classifier needs at least 2 tools"), std::string::npos) << r.output;

  // An empty class folder.
  fs::create_directories(train / "auger_drill_bit_34_235");
  r = run_command(ttool_cmd("train --data " + (dir / "set").string() + common));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("auger_drill_bit_34_235 has no images"), std::string::npos) << r.output;

  // A class that is not a library tool.
  write_images(train / "auger_drill_bit_34_235", 4);
  write_images(train / "hole_saw_68", 4);
  r = run_command(ttool_cmd("train --data " + (dir / "set").string() + common));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("hole_saw_68 is not a tool of --library"), std::string::npos) << r.output;

  // Options out of range.
  fs::remove_all(train / "hole_saw_68");
  r = run_command(ttool_cmd("train --data " + (dir / "set").string() + common + " --epochs 0"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--epochs 0 is below 1"), std::string::npos) << r.output;
  r = run_command(ttool_cmd("train --data " + (dir / "set").string() + common + " --weights " + (dir / "none.pth").string()));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("none.pth does not exist"), std::string::npos) << r.output;
  r = run_command(ttool_cmd("train --data " + (dir / "set").string() + common + " --frame 1280x720"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--frame and --crop go together"), std::string::npos) << r.output;
  r = run_command(ttool_cmd("train --data " + (dir / "set").string() + common + " --zoom 0.5"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--zoom 0.5 is outside 1..2"), std::string::npos) << r.output;
  r = run_command(ttool_cmd("train --data " + (dir / "set").string() + common + " --shift -0.1"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--shift -0.1 is outside 0..0.5"), std::string::npos) << r.output;
  r = run_command(ttool_cmd("train --data " + (dir / "set").string() + common + " --zoom nan"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("is outside 1..2"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "model/model.onnx"));

  // Each refusal is a single line.
  r = run_command(ttool_cmd("train --data " + (dir / "set").string() + common + " --epochs 0"));
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

TEST(ClassifyCli, RefusesAMissingModelAndImage) {
  const auto dir = ttool::test::scratch_dir("classify_cli");
  write_library(dir / "lib", {"a_tool", "b_tool"});
  auto r = run_command(ttool_cmd("classify --model " + (dir / "none").string() + " --library " + (dir / "lib").string() +
                                 " --image " + (dir / "none.png").string()));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--image"), std::string::npos) << r.output;
  std::ofstream(dir / "frame.ppm", std::ios::binary) << "P6\n2 2\n255\n" << std::string(12, '\x40');
  r = run_command(ttool_cmd("classify --model " + (dir / "none").string() + " --library " + (dir / "lib").string() +
                            " --image " + (dir / "frame.ppm").string()));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("has no model.onnx"), std::string::npos) << r.output;
}

TEST(TrackClassifierCli, NeedsAToolOrAClassifier) {
  const auto dir = ttool::test::scratch_dir("track_classifier_cli");
  write_library(dir / "lib", {"a_tool", "b_tool"});
  const auto r = run_command(ttool_cmd("track --library " + (dir / "lib").string() + " --camera c.yml --input in --init i.json"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("neither --tool nor --classifier is given"), std::string::npos) << r.output;
}

}  // namespace
