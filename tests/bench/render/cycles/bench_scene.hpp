#pragma once
// The benchmark scene: a catalogue drill bit in brushed steel lying on a Lambertian floor under
// an HDR environment, seen by a pinhole camera from above. World frame: z up, floor z = 0, mm.
#include <filesystem>
#include <string>

#include "ttool/core/camera.hpp"
#include "ttool/render/scene.hpp"

namespace ttool::bench {

struct BenchScene {
  render::Scene scene;
  Camera camera = Camera::pinhole(1, 1, 1.0, 1.0, 0.0, 0.0);
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  std::string tool_id;
  std::size_t triangles = 0;
};

// The tool's model (mm, canonical frame) is `mesh_file`, with brush directions from a
// brush.txt beside it when there is one; with `mesh_file` empty, <library>/<tool_id>/model.obj
// of a tool library (`ttool library add-parametric <tool_id> --library <library>`).
BenchScene make_bench_scene(const std::string& tool_id, const std::filesystem::path& library,
                            const std::filesystem::path& mesh_file, const std::filesystem::path& hdri, int size_px);

}  // namespace ttool::bench
