#include "geometry/embree_handles.h"

#include <stdexcept>

namespace ct {

const char* embreeErrorName(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE: return "RTC_ERROR_NONE";
    case RTC_ERROR_UNKNOWN: return "RTC_ERROR_UNKNOWN";
    case RTC_ERROR_INVALID_ARGUMENT: return "RTC_ERROR_INVALID_ARGUMENT";
    case RTC_ERROR_INVALID_OPERATION: return "RTC_ERROR_INVALID_OPERATION";
    case RTC_ERROR_OUT_OF_MEMORY: return "RTC_ERROR_OUT_OF_MEMORY";
    case RTC_ERROR_UNSUPPORTED_CPU: return "RTC_ERROR_UNSUPPORTED_CPU";
    case RTC_ERROR_CANCELLED: return "RTC_ERROR_CANCELLED";
  }
  return "RTC_ERROR_(unrecognised)";
}

void EmbreeErrorLog::attach(RTCDevice device) { rtcSetDeviceErrorFunction(device, &EmbreeErrorLog::callback, this); }

void EmbreeErrorLog::callback(void* user, RTCError code, const char* message) {
  auto* self = static_cast<EmbreeErrorLog*>(user);
  const std::lock_guard<std::mutex> lock(self->m_mutex);
  if (self->m_firstName.empty()) {
    self->m_firstName = embreeErrorName(code);
    self->m_firstMessage = message ? message : "(no message)";
  }
}

void EmbreeErrorLog::throwIfError(const char* what) {
  std::string name, message;
  {
    const std::lock_guard<std::mutex> lock(m_mutex);
    name.swap(m_firstName);
    message.swap(m_firstMessage);
  }
  if (!name.empty()) throw std::runtime_error("Embree error " + name + " while " + what + ": " + message);
}

}  // namespace ct
