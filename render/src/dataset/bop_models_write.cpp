#include "bop_json_layout.hpp"
#include "bop_models.hpp"
#include "dataset_layout.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/library.hpp"
#include "ttool/core/mesh_io.hpp"

namespace ttool::render::dataset {

std::vector<std::string> read_typologies(const DatasetInfo& info) {
  const ToolLibrary library = ToolLibrary::open(info.library_root);
  std::vector<std::string> typologies;
  for (const std::string& id : info.tool_ids) typologies.push_back(library.get(id).typology);
  return typologies;
}

std::vector<std::string> write_bop_models(const DatasetInfo& info) {
  const ToolLibrary library = ToolLibrary::open(info.library_root);
  const std::filesystem::path models_dir = info.out_dir / "bop" / "models";
  std::vector<std::string> typologies;
  std::vector<std::pair<int, nlohmann::json>> infos;
  for (std::size_t i = 0; i < info.tool_ids.size(); ++i) {
    const std::string& id = info.tool_ids[i];
    const int obj_id = static_cast<int>(i) + 1;
    typologies.push_back(library.get(id).typology);
    const TriangleMesh mesh = read_mesh(library.model_path(id));
    write_file_atomic(models_dir / ("obj_" + id6(obj_id) + ".ply"),
                      bop_ply_text(mesh, "ttool tool " + id + ", millimetres, canonical tool frame"));
    const ModelInfo m = measure_model(mesh);
    infos.emplace_back(obj_id, nlohmann::json{{"diameter", m.diameter},
                                              {"min_x", m.min.x()},
                                              {"min_y", m.min.y()},
                                              {"min_z", m.min.z()},
                                              {"size_x", m.size.x()},
                                              {"size_y", m.size.y()},
                                              {"size_z", m.size.z()}});
  }
  write_file_atomic(models_dir / "models_info.json", keyed_json_text(infos));
  return typologies;
}

}  // namespace ttool::render::dataset
