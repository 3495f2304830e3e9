#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "ttool/core/triangle_mesh.hpp"

namespace ttool::mesh {

// A picture of a model for a person to look at: four orthographic views (side along -y, side
// along +x, a three-quarter view and the view onto the tip from +z) in a 2×2 grid, or, for a slim
// model along z, the two side views across the full width above the other two; each fitted to its
// cell, flat Lambert shading from a z-buffer rasteriser, a scale bar per view, and text lines on
// top (the tool id, its dimensions). Deterministic: the same mesh and text give the same pixels.
struct PreviewOptions {
  int width = 640;
  int height = 480;
  std::vector<std::string> text;  // drawn top-left, one line each (ASCII)
};

cv::Mat render_preview(const TriangleMesh& mesh, const PreviewOptions& options);

// Renders and writes a PNG through write_file_atomic; throws ttool::Error naming the file.
void write_preview_png(const TriangleMesh& mesh, const PreviewOptions& options, const std::filesystem::path& path);

}  // namespace ttool::mesh
