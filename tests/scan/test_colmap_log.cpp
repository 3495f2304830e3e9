// COLMAP's log lines as progress, and the subprocess runner.
#include <gtest/gtest.h>

#include "test_data.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"
#include "ttool/scan/colmap_log.hpp"
#include "ttool/scan/colmap_process.hpp"

namespace {

using ttool::scan::ColmapStage;
using ttool::scan::parse_colmap_progress;

TEST(ColmapLog, FeatureLinesGiveFilesDone) {
  const auto p = parse_colmap_progress(ColmapStage::Features, "Processed file [3/11]", 11);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->done, 3u);
  EXPECT_EQ(p->total, 11u);
  EXPECT_FALSE(parse_colmap_progress(ColmapStage::Features, "  Name:            kermit001.jpg", 11));
  EXPECT_FALSE(parse_colmap_progress(ColmapStage::Features, "Processed file [3/0]", 11));
}

TEST(ColmapLog, MatchingBlocksRunRowByRow) {
  const auto p = parse_colmap_progress(ColmapStage::Matching, "Matching block [2/3, 1/3] in 11.877s", 30);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->done, 4u);
  EXPECT_EQ(p->total, 9u);
  const auto s = parse_colmap_progress(ColmapStage::Matching, "Matching image [5/20] in 0.2s", 20);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->done, 5u);
  EXPECT_EQ(s->total, 20u);
  EXPECT_FALSE(parse_colmap_progress(ColmapStage::Matching, "Elapsed time: 0.198 [minutes]", 20));
}

TEST(ColmapLog, MapperCountsRegisteredImages) {
  const auto init = parse_colmap_progress(ColmapStage::Mapping, "Initializing with image pair #1 and #8", 11);
  ASSERT_TRUE(init);
  EXPECT_EQ(init->done, 2u);
  const auto p = parse_colmap_progress(ColmapStage::Mapping, "Registering image #10 (6)", 11);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->done, 6u);
  EXPECT_EQ(p->total, 11u);
  EXPECT_FALSE(parse_colmap_progress(ColmapStage::Mapping, "  => Retriangulated observations: 0", 11));
}

TEST(ColmapProcess, MissingExecutableSaysHowToInstall) {
  try {
    ttool::scan::find_colmap("/nonexistent/colmap");
    FAIL() << "a missing COLMAP was found";
  } catch (const ttool::Error& e) {
    EXPECT_NE(std::string(e.what()).find("sudo apt install colmap"), std::string::npos) << e.what();
  }
}

TEST(ColmapProcess, OutputIsLoggedLineByLineWithTheExitCode) {
  const auto dir = ttool::test::scratch_dir("colmap_process");
  std::vector<std::string> seen;
  const auto r = ttool::scan::run_colmap("/bin/sh", {"-c", "echo 'Processed file [1/2]'; echo oops >&2; exit 3"},
                                         dir / "logs" / "x.log", [&](const std::string& l) { seen.push_back(l); });
  EXPECT_EQ(r.exit_code, 3);
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0], "Processed file [1/2]");
  EXPECT_EQ(seen[1], "oops");
  const std::string log = ttool::read_file(dir / "logs" / "x.log");
  EXPECT_NE(log.find("oops"), std::string::npos) << log;
}

}  // namespace
