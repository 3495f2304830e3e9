#pragma once
// The tracker model stored beside a library tool's mesh: L/<id>/tracker_model.bin.
#include <filesystem>
#include <string>

#include "ttool/core/library.hpp"
#include "ttool/track/viewpoint_model.hpp"

namespace ttool::track {

inline constexpr const char* kTrackerModelFile = "tracker_model.bin";

std::filesystem::path tracker_model_path(const ToolLibrary& library, const std::string& id);

// Builds the model from the tool's mesh and records the mesh's sha256 in it, without writing it
// (a model for another rig, kept in memory). Throws ttool::Error for an unknown id.
ViewpointModel build_tracker_model(const ToolLibrary& library, const std::string& id,
                                   const ViewpointModelOptions& options = {});

// Builds the model as build_tracker_model does and writes it atomically
// under the library's exclusive lock. Throws ttool::Error for an unknown id.
ViewpointModel prepare_tracker_model(const ToolLibrary& library, const std::string& id,
                                     const ViewpointModelOptions& options = {});

// Reads the tool's tracker model; throws ttool::Error, suggesting prepare-tracker, when it is
// missing or was made from a different mesh than the one now in the library.
ViewpointModel load_tracker_model(const ToolLibrary& library, const std::string& id);

}  // namespace ttool::track
