#include "internal/embree_handles.h"

#include "nav/core/errors.h"

namespace semnav::sim::internal {
namespace {

const char* ErrorName(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE: return "none";
    case RTC_ERROR_UNKNOWN: return "unknown";
    case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
    case RTC_ERROR_CANCELLED: return "cancelled";
  }
  return "?";
}

}  // namespace

std::string EmbreeDeviceConfig() { return std::string("isa=").append(kEmbreeIsa).append(",verbose=0"); }

Device::Device() {
  device_ = rtcNewDevice(EmbreeDeviceConfig().c_str());
  if (device_ == nullptr) {
    throw InternalError("Embree: rtcNewDevice(\"" + EmbreeDeviceConfig() + "\") failed: " +
                        ErrorName(rtcGetDeviceError(nullptr)));
  }
  rtcSetDeviceErrorFunction(device_, &Device::OnError, this);
}

Device::~Device() { rtcReleaseDevice(device_); }

void Device::OnError(void* user, RTCError code, const char* message) {
  auto* self = static_cast<Device*>(user);
  const std::lock_guard<std::mutex> lock(self->mutex_);
  if (self->last_error_.empty()) {
    self->last_error_ = std::string(ErrorName(code)) + ": " + (message ? message : "");
  }
}

void Device::Check(const char* what) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!last_error_.empty()) {
    const std::string message = "Embree error in " + std::string(what) + ": " + last_error_;
    last_error_.clear();
    throw InternalError(message);
  }
}

}  // namespace semnav::sim::internal
