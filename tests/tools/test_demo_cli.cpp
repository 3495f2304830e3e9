// `ttool demo`, the README's first command, run end to end on its built-in default.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "run_command.hpp"
#include "test_data.hpp"
#include "ttool/core/library.hpp"

namespace {

namespace fs = std::filesystem;

TEST(Demo, RunsEveryBuiltStageAndWritesWhatItAnnounces) {
  const fs::path out = ttool::test::scratch_dir("demo");
  const auto r = ttool::test::run_command(std::string(TTOOL_EXE) + " demo --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("demo finished"), std::string::npos) << r.output;

  // The 11 tools of the TTool paper, each with its preview and its tracker model (2,562 views of
  // 200 points: docs/formats/tracker-model.md gives the size).
  const auto library = ttool::ToolLibrary::open(out / "library");
  ASSERT_EQ(library.ids().size(), 11u);
  for (const auto& id : library.ids()) {
    EXPECT_GT(fs::file_size(out / "previews" / (id + ".png")), 10000u) << id;
    const fs::path tracker_model = out / "library" / id / "tracker_model.bin";
    ASSERT_TRUE(fs::exists(tracker_model)) << id;
    EXPECT_EQ(fs::file_size(tracker_model), 140u + 2562u * (16u + 200u * 48u)) << id;
  }
  EXPECT_TRUE(fs::exists(out / "ttool" / "config.yml"));
  // A board a user can print: the PDF and the board.yaml the scan stage reads.
  EXPECT_GT(fs::file_size(out / "board" / "board.pdf"), 1000u);
  std::ifstream yaml(out / "board" / "board.yaml");
  const std::string text((std::istreambuf_iterator<char>(yaml)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("charuco"), std::string::npos) << text.substr(0, 300);
  // Four rendered training images, with the contact sheet a person looks at.
  EXPECT_GT(fs::file_size(out / "render" / "classifier" / "mosaic.jpg"), 5000u);
  std::size_t rgb = 0;
  for (const auto& e : fs::recursive_directory_iterator(out / "render" / "classifier" / "bop"))
    if (e.path().parent_path().filename() == "rgb") ++rgb;
  EXPECT_EQ(rgb, 4u);
}

}  // namespace
