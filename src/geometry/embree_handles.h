#pragma once
// RAII owners for Embree handles and the one device error callback. Internal to
// geometry/ (only the .cpp files that talk to Embree include it).

#include <embree3/rtcore.h>

#include <mutex>
#include <string>
#include <utility>

namespace ct {

/// Owns one reference to an Embree object; move-only.
template <class Handle, void (*Release)(Handle)>
class EmbreeRef {
 public:
  EmbreeRef() = default;
  explicit EmbreeRef(Handle h) : m_h(h) {}
  EmbreeRef(const EmbreeRef&) = delete;
  EmbreeRef& operator=(const EmbreeRef&) = delete;
  EmbreeRef(EmbreeRef&& o) noexcept : m_h(std::exchange(o.m_h, nullptr)) {}
  EmbreeRef& operator=(EmbreeRef&& o) noexcept {
    if (this != &o) {
      reset();
      m_h = std::exchange(o.m_h, nullptr);
    }
    return *this;
  }
  ~EmbreeRef() { reset(); }

  Handle get() const { return m_h; }
  explicit operator bool() const { return m_h != nullptr; }
  void reset() {
    if (m_h) Release(m_h);
    m_h = nullptr;
  }

 private:
  Handle m_h = nullptr;
};

using DeviceRef = EmbreeRef<RTCDevice, rtcReleaseDevice>;
using SceneRef = EmbreeRef<RTCScene, rtcReleaseScene>;
using GeometryRef = EmbreeRef<RTCGeometry, rtcReleaseGeometry>;

/// "RTC_ERROR_INVALID_ARGUMENT" etc.
const char* embreeErrorName(RTCError code);

/// Collects the errors Embree reports through its device callback (first one kept,
/// thread-safe); the build turns a recorded error into an exception.
class EmbreeErrorLog {
 public:
  /// Registers the callback on the device.
  void attach(RTCDevice device);
  /// Throws std::runtime_error("Embree error <NAME> while <what>: <message>") if an error was recorded.
  void throwIfError(const char* what);

 private:
  static void callback(void* user, RTCError code, const char* message);
  std::mutex m_mutex;
  std::string m_firstName;
  std::string m_firstMessage;
};

}  // namespace ct
