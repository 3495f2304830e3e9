// Frames written in any order, by two writers into one OUT, or across a kill and resume, give
// the same bytes as one in-order run once finalize() has run.
#include <gtest/gtest.h>

#include <random>
#include <thread>

#include "dataset_writer_fixtures.hpp"
#include "ttool/core/atomic_file.hpp"

namespace ttool::render {
namespace {

namespace fs = std::filesystem;

class DatasetWriterOrder : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ttool::test::scratch_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    library_ = test::make_two_tool_library(dir_ / "library");
  }
  // One writer, the frames in order, then finalize.
  fs::path reference_run() {
    const fs::path out = dir_ / "reference";
    DatasetWriter writer(test::two_tool_info(out, library_));
    for (const auto& k : test::all_frame_keys()) writer.write_frame(test::synthetic_frame(k.scene_id, k.image_id, k.is_validation));
    writer.finalize();
    return out;
  }
  fs::path dir_;
  fs::path library_;
};

TEST_F(DatasetWriterOrder, ShuffledFramesGiveTheSameBytes) {
  const fs::path reference = reference_run();
  auto keys = test::all_frame_keys();
  std::mt19937 rng(7);
  std::shuffle(keys.begin(), keys.end(), rng);
  const fs::path out = dir_ / "shuffled";
  DatasetWriter writer(test::two_tool_info(out, library_));
  for (const auto& k : keys) writer.write_frame(test::synthetic_frame(k.scene_id, k.image_id, k.is_validation));
  writer.finalize();
  const std::size_t files = test::expect_same_directory(reference, out);
  // 12 frames × (record, thumbnail, rgb, depth, 2–4 masks) + classify copies + aggregates.
  EXPECT_GT(files, 100u);
  // finalize() again changes nothing.
  writer.finalize();
  test::expect_same_directory(reference, out);
}

TEST_F(DatasetWriterOrder, TwoConcurrentShardsGiveTheSameBytes) {
  const fs::path reference = reference_run();
  const fs::path out = dir_ / "sharded";
  const auto keys = test::all_frame_keys();
  // Two writers on two threads, odd and even frames, each finalizing when done (as two
  // `ttool render --shard` processes would); the later finalize sees every record.
  auto shard = [&](std::size_t which) {
    DatasetWriter writer(test::two_tool_info(out, library_));
    for (std::size_t i = which; i < keys.size(); i += 2) {
      const auto& k = keys[keys.size() - 1 - i];  // reverse order, for good measure
      writer.write_frame(test::synthetic_frame(k.scene_id, k.image_id, k.is_validation));
    }
    writer.finalize();
  };
  std::thread a(shard, 0), b(shard, 1);
  a.join();
  b.join();
  DatasetWriter(test::two_tool_info(out, library_)).finalize();
  test::expect_same_directory(reference, out);
}

TEST_F(DatasetWriterOrder, KilledWriteIsRedoneOnResume) {
  const fs::path reference = reference_run();
  const fs::path out = dir_ / "resumed";
  const auto keys = test::all_frame_keys();
  {
    DatasetWriter writer(test::two_tool_info(out, library_));
    for (const auto& k : keys) writer.write_frame(test::synthetic_frame(k.scene_id, k.image_id, k.is_validation));
    // No finalize: the process "dies" here, in the middle of frame (2, 1). Its record is missing,
    // one of its files is cut short, and write_file_atomic left a temporary behind; a killed
    // finalize left one too.
    const fs::path rgb = out / "bop" / "train_pbr" / "000002" / "rgb" / "000001.png";
    ttool::write_file_atomic(rgb, ttool::read_file(rgb).substr(0, 40));
    fs::remove(writer.record_path(2, 1));
    ttool::write_file_atomic(out / "bop" / "train_pbr" / "000002" / "mask" / ".000001_000000.png.tmp-Ab12Cd", "partial");
    ttool::write_file_atomic(out / "bop" / "train_pbr" / "000000" / ".scene_gt.json.tmp-Zx98Yw", "{\"0\": [");
  }
  DatasetWriter writer(test::two_tool_info(out, library_));
  int redone = 0;
  for (const auto& k : keys) {
    if (writer.has_frame(k.scene_id, k.image_id)) continue;
    writer.write_frame(test::synthetic_frame(k.scene_id, k.image_id, k.is_validation));
    ++redone;
  }
  EXPECT_EQ(redone, 1);
  writer.finalize();
  test::expect_same_directory(reference, out);
}

TEST_F(DatasetWriterOrder, TemporariesOfFramesInProgressAreKept) {
  const fs::path out = dir_ / "in_progress";
  DatasetWriter writer(test::two_tool_info(out, library_));
  writer.write_frame(test::synthetic_frame(0, 0, false));
  // Frame (0, 1) is being written by another shard right now: its temporary must survive.
  const fs::path in_progress = out / "bop" / "train_pbr" / "000000" / "rgb" / ".000001.png.tmp-Qw12Er";
  const fs::path stale = out / "bop" / "train_pbr" / "000000" / "rgb" / ".000000.png.tmp-Qw12Er";
  ttool::write_file_atomic(in_progress, "x");
  ttool::write_file_atomic(stale, "x");
  writer.finalize();
  EXPECT_TRUE(fs::exists(in_progress));
  EXPECT_FALSE(fs::exists(stale));
}

}  // namespace
}  // namespace ttool::render
