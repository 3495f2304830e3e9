#pragma once
// The tracker model stored beside a library tool's mesh: L/<id>/tracker_model.bin.
#include <filesystem>
#include <string>

#include "ttool/core/library.hpp"
#include "ttool/track/viewpoint_model.hpp"

namespace ttool::track {

inline constexpr const char* kTrackerModelFile = "tracker_model.bin";

std::filesystem::path tracker_model_path(const ToolLibrary& library, const std::string& id);

// Builds the model from the tool's mesh, records the mesh's sha256 in it and writes it atomically
// under the library's exclusive lock. Throws ttool::Error for an unknown id.
ViewpointModel prepare_tracker_model(const ToolLibrary& library, const std::string& id,
                                     const ViewpointModelOptions& options = {});

// Reads the tool's tracker model; throws ttool::Error, suggesting prepare-tracker, when it is
// missing or was made from a different mesh than the one now in the library.
ViewpointModel load_tracker_model(const ToolLibrary& library, const std::string& id);

}  // namespace ttool::track
