#pragma once
#include <embree3/rtcore.h>

#include <memory>

namespace ttool::render {

// The process-wide Embree device (created on first use). Embree errors are turned into
// ttool::Error by check_embree().
RTCDevice embree_device();
void check_embree(const char* what);

// Owning handles.
struct EmbreeSceneDeleter {
  void operator()(RTCSceneTy* scene) const { rtcReleaseScene(scene); }
};
using EmbreeScene = std::unique_ptr<RTCSceneTy, EmbreeSceneDeleter>;

}  // namespace ttool::render
