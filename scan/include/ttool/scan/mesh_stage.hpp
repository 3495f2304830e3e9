#pragma once
// The mesh stage of a scan: a `ttool scan` WORKDIR (metric cameras in the board frame) to a
// watertight tool-head model in the library. Silhouettes (or the user's masks) → visual hull →
// isolation of the tool head → CGAL wrap, remesh, decimation and QA → canonical frame → library
// entry with its provenance, and the HTML report. docs/scan.md describes it step by step.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ttool/core/tool_entry.hpp"
#include "ttool/core/triangle_mesh.hpp"
#include "ttool/mesh/canonical_frame.hpp"
#include "ttool/mesh/isolate.hpp"
#include "ttool/mesh/plate.hpp"
#include "ttool/mesh/silhouette.hpp"
#include "ttool/mesh/visual_hull.hpp"
#include "ttool/mesh/wrap.hpp"

namespace ttool::scan {

struct MeshStageOptions {
  std::filesystem::path workdir;                // a `ttool scan` WORKDIR: sparse/ (mm, board frame) and scan.json
  std::optional<std::filesystem::path> images;  // default: scan.json's images_dir
  std::optional<std::filesystem::path> board;   // default: scan.json's board file
  std::optional<std::filesystem::path> masks;   // user masks: MASKS/<photo name>.png, > 127 = tool
  std::optional<std::filesystem::path> point_cloud;  // a dense PLY in the board frame (mm) to fuse
  double point_cloud_unit_scale = 1.0;          // e.g. 1000 for a PLY in metres
  std::string tool_id;                          // the library id; its typology picks the frame convention
  std::filesystem::path library;
  bool overwrite = false;                       // replace an existing tool of that id
  // Shank length hidden in the stand (mm): the canonical origin is this far below the lowest
  // visible point. Measure it (or push the bit in to a marked depth).
  double hidden_length_mm = 0.0;
  double capture_height_mm = 350.0;             // how high above the board the tool may reach
  // A flat tool's thickness (mm), measured with a calliper: the hull's points are pressed into a
  // slab this thick around its mid-plane (mesh/plate.hpp). 0 = not a plate.
  double plate_thickness_mm = 0.0;
  mesh::SilhouetteOptions silhouettes;
  mesh::HullOptions hull;                       // bounds come from the capture volume
  mesh::IsolationOptions isolation;
  mesh::WrapOptions wrap;
  bool write_report = true;
  bool progress = true;
};

struct MeshStageResult {
  TriangleMesh model;                 // canonical frame, mm, as stored
  ToolEntry entry;                    // as stored in the library
  std::vector<std::string> image_names;
  std::vector<mesh::Silhouette> silhouettes;  // per registered photo, same order
  mesh::CarveStats carve;
  mesh::IsolatedTool isolated;        // points cleared after use; the stand cut and profile stay
  std::optional<mesh::PlateFit> plate;  // with plate_thickness_mm
  std::optional<mesh::DiscClip> disc_clip;  // circular saw blades
  mesh::WrapReport wrap;
  mesh::CanonicalFrame frame;
  std::optional<std::filesystem::path> report;  // WORKDIR/report.html
  nlohmann::json summary;             // what WORKDIR/mesh.json holds
  double seconds = 0.0;
};

// Runs the stage. Each failure is a ttool::Error of one sentence; the library is only touched by
// its final atomic add, so a failure or a kill leaves it as it was.
MeshStageResult run_mesh_stage(const MeshStageOptions& options);

}  // namespace ttool::scan
