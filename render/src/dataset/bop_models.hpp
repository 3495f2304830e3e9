#pragma once
// BOP's models/ folder: one PLY per tool (obj_XXXXXX.ply, mm) and models_info.json.
#include <Eigen/Core>
#include <string>

#include "ttool/core/triangle_mesh.hpp"
#include "ttool/render/dataset_frame.hpp"

namespace ttool::render::dataset {

struct ModelInfo {
  double diameter = 0.0;  // the largest distance between two vertices, mm
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
};

// Exact: every vertex pair that could beat the best distance so far is compared.
ModelInfo measure_model(const TriangleMesh& mesh);

// ASCII PLY as bop_toolkit's load_ply reads it: x y z and area-weighted unit vertex normals
// nx ny nz as floats (6 decimals), faces as `list uchar int vertex_indices`.
std::string bop_ply_text(const TriangleMesh& mesh, const std::string& comment);

// Reads every tool of info.tool_ids from info.library_root (core read_mesh) and writes
// OUT/bop/models/obj_<obj_id:06d>.ply and OUT/bop/models/models_info.json. Returns the
// typology of each tool, in obj_id order (COCO's supercategory).
std::vector<std::string> write_bop_models(const DatasetInfo& info);

// The typologies alone, for writers that do not write BOP.
std::vector<std::string> read_typologies(const DatasetInfo& info);

}  // namespace ttool::render::dataset
