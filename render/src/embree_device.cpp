#include "embree_device.hpp"

#include <mutex>
#include <string>

#include "ttool/core/error.hpp"

namespace ttool::render {
namespace {

// Embree reports on the calling thread; check_embree() quotes the text.
thread_local std::string last_embree_message;

void on_embree_error(void*, RTCError, const char* message) { last_embree_message = message ? message : ""; }

}  // namespace

RTCDevice embree_device() {
  static std::once_flag once;
  static RTCDevice device = nullptr;
  std::call_once(once, [] {
    device = rtcNewDevice("verbose=0");
    if (!device) {
      throw Error("cannot create the Embree device (" + std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) +
                  "); check that libembree3 supports this CPU.");
    }
    rtcSetDeviceErrorFunction(device, on_embree_error, nullptr);
  });
  return device;
}

void check_embree(const char* what) {
  const RTCError error = rtcGetDeviceError(embree_device());
  if (error != RTC_ERROR_NONE) {
    throw Error(std::string("Embree failed while ") + what + " (error " + std::to_string(static_cast<int>(error)) +
                ": " + last_embree_message + "); check the scene geometry for invalid or huge meshes.");
  }
}

}  // namespace ttool::render
