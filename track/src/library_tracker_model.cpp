#include "ttool/track/library_tracker_model.hpp"

#include "ttool/core/error.hpp"
#include "ttool/core/file_lock.hpp"
#include "ttool/core/mesh_io.hpp"
#include "ttool/core/sha256.hpp"

namespace ttool::track {

namespace {
std::string prepare_hint(const ToolLibrary& library, const std::string& id) {
  return "run `ttool library prepare-tracker " + id + " --library " + library.root().string() + "`";
}
}  // namespace

std::filesystem::path tracker_model_path(const ToolLibrary& library, const std::string& id) {
  return library.tool_dir(id) / kTrackerModelFile;
}

ViewpointModel build_tracker_model(const ToolLibrary& library, const std::string& id, const ViewpointModelOptions& options) {
  ToolEntry entry;
  TriangleMesh mesh;
  {
    const FileLock lock(library.root() / ".lock", FileLock::Mode::shared);
    entry = library.get(id);
    mesh = read_mesh(library.model_path(id));
  }
  ViewpointModel model = build_viewpoint_model(mesh, options);
  model.model_sha256 = entry.model_sha256;
  return model;
}

ViewpointModel prepare_tracker_model(const ToolLibrary& library, const std::string& id, const ViewpointModelOptions& options) {
  ViewpointModel model = build_tracker_model(library, id, options);
  const std::filesystem::path model_file = library.model_path(id);
  // ToolLibrary's own readers take the lock too, so under it only files are read directly.
  const FileLock lock(library.root() / ".lock", FileLock::Mode::exclusive);
  // The model may have been replaced while the views were built.
  if (!std::filesystem::exists(model_file) || sha256_file_hex(model_file) != model.model_sha256)
    throw Error("Tool " + id + " in " + library.root().string() + " changed while its tracker model was built; run prepare-tracker again.");
  write_tracker_model(model, tracker_model_path(library, id));
  return model;
}

ViewpointModel load_tracker_model(const ToolLibrary& library, const std::string& id) {
  const FileLock lock(library.root() / ".lock", FileLock::Mode::shared);
  const ToolEntry entry = library.get(id);
  const std::filesystem::path path = tracker_model_path(library, id);
  if (!std::filesystem::exists(path)) throw Error("Tool " + id + " has no tracker model " + path.string() + "; " + prepare_hint(library, id) + ".");
  ViewpointModel model = read_tracker_model(path);
  if (model.model_sha256 != entry.model_sha256)
    throw Error("The tracker model " + path.string() + " was made from another version of the mesh; " + prepare_hint(library, id) + ".");
  return model;
}

}  // namespace ttool::track
