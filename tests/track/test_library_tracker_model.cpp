// The tracker model beside a library tool: prepared, found again, and refused when stale.
#include <gtest/gtest.h>

#include <filesystem>

#include "test_data.hpp"
#include "ttool/core/error.hpp"
#include "ttool/core/library.hpp"
#include "ttool/track/library_tracker_model.hpp"

namespace {

using namespace ttool;

// A closed 20 × 30 × 50 mm box with outward faces and its true QA record.
std::pair<ToolEntry, TriangleMesh> box_tool() {
  TriangleMesh mesh;
  for (int i = 0; i < 8; ++i) mesh.vertices.emplace_back(i & 1 ? 20.0 : 0.0, i & 2 ? 30.0 : 0.0, i & 4 ? 50.0 : 0.0);
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh.faces.emplace_back(q[0], q[1], q[2]);
    mesh.faces.emplace_back(q[0], q[2], q[3]);
  }
  ToolEntry entry;
  entry.id = "box_20_30_50";
  entry.typology = "unclassified";
  entry.source = ToolSource::imported;
  entry.qa.closed = entry.qa.manifold = entry.qa.outward = true;
  entry.qa.self_intersections = false;
  entry.qa.volume_mm3 = 20.0 * 30.0 * 50.0;
  entry.qa.area_mm2 = 2.0 * (20.0 * 30.0 + 20.0 * 50.0 + 30.0 * 50.0);
  entry.qa.bbox_min = Eigen::Vector3d::Zero();
  entry.qa.bbox_max = Eigen::Vector3d(20.0, 30.0, 50.0);
  entry.qa.triangles = mesh.faces.size();
  entry.qa.vertices = mesh.vertices.size();
  return {entry, mesh};
}

TEST(LibraryTrackerModel, PreparedBesideTheModelLoadedAgainAndRefusedWhenStale) {
  const auto dir = test::scratch_dir("library_tracker");
  ToolLibrary library = ToolLibrary::create_or_open(dir / "lib");
  const auto [entry, mesh] = box_tool();
  const ToolEntry stored = library.add(entry, mesh);

  track::ViewpointModelOptions options;
  options.sphere_subdivisions = 1;
  options.points_per_view = 20;
  options.image_size = 128;
  const auto prepared = track::prepare_tracker_model(library, stored.id, options);
  EXPECT_EQ(prepared.model_sha256, stored.model_sha256);
  EXPECT_TRUE(std::filesystem::exists(dir / "lib" / stored.id / "tracker_model.bin"));
  const auto loaded = track::load_tracker_model(library, stored.id);
  EXPECT_EQ(track::to_tracker_model_bytes(loaded), track::to_tracker_model_bytes(prepared));
  EXPECT_TRUE(validate_library(library).ok());

  // A model made from another mesh is refused, with the command that fixes it.
  auto stale = prepared;
  stale.model_sha256 = std::string(64, '0');
  track::write_tracker_model(stale, track::tracker_model_path(library, stored.id));
  try {
    track::load_tracker_model(library, stored.id);
    FAIL() << "a stale tracker model was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("prepare-tracker"), std::string::npos) << e.what();
  }
  EXPECT_THROW(track::load_tracker_model(library, "no_such_tool"), Error);
  EXPECT_THROW(track::prepare_tracker_model(library, "no_such_tool", options), Error);
}

}  // namespace
