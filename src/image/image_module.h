#pragma once
// Loading the image backend (image_backend.h). With CT_IMAGE_MODULE=ON the OpenImageIO
// code lives in the module curvetrace_oiio.so, loaded with dlopen the first time an image
// is read, written, resized or lettered; the dynamic loader's work for OIIO's ~260
// libraries (0.3-0.5 s) is then paid only by processes that use images. Commands that will
// certainly write images call preloadImageModule() as soon as they know it (once their input
// is parsed), so that the load runs on a background thread while they build and render.
//
// Where the module is looked for, in this order:
//   1. $CURVETRACE_IMAGE_MODULE, a full path; when set, nothing else is tried;
//   2. next to the running executable (the folder of /proc/self/exe);
//   3. <that folder>/../lib/curvetrace/ (an installed layout);
//   4. the build tree's own copy (an absolute path fixed at compile time), which is how
//      the test executables in build/tests/*/ find it.
// With CT_IMAGE_MODULE=OFF the backend is linked in and none of this happens.

#include "image/image_backend.h"

#include <string>
#include <vector>

namespace ct {

/// The backend, loaded on the first call (by whichever thread gets there first; the others
/// wait for it). ImageError when it cannot be loaded, its message naming every path tried
/// with the loader's reason; every later call throws the same error.
const ImageBackend& imageBackend();

/// Waits, when destroyed, for a load started by preloadImageModule() to finish. A load must
/// not still be running when the process exits: the libraries being initialised register
/// their static destructors as they go, and exit() would run those while their constructors
/// are still at work in the loading thread (a crash seen with libproj). So a command keeps the
/// object alive until it returns; its destructor waits at most for the rest of the load.
class [[nodiscard]] ImageModulePreload {
 public:
  ImageModulePreload() = default;  ///< waits for nothing
  ImageModulePreload(ImageModulePreload&& other) noexcept : m_waits(other.m_waits) {
    other.m_waits = false;
  }
  ImageModulePreload& operator=(ImageModulePreload&&) = delete;
  ImageModulePreload(const ImageModulePreload&) = delete;
  ImageModulePreload& operator=(const ImageModulePreload&) = delete;
  ~ImageModulePreload();

 private:
  friend ImageModulePreload preloadImageModule();
  explicit ImageModulePreload(bool waits) : m_waits(waits) {}
  bool m_waits = false;
};

/// Starts loading the backend on a background thread and returns at once; starts nothing when
/// a load has started already or the backend is linked in. A failure is not reported here but
/// by the next imageBackend() (or throwIfImageModuleFailed()). Keep the result alive while the
/// process works (see ImageModulePreload).
ImageModulePreload preloadImageModule();

/// ImageError (the same as imageBackend() would throw) when a load has already finished and
/// failed; otherwise returns at once, without waiting for or starting a load. Lets a command
/// give up before a long render whose result it could not write.
void throwIfImageModuleFailed();

/// True once the backend has been loaded successfully (always true when it is linked in).
bool imageModuleLoaded();

/// The module paths a load tries, in order (see above); empty when the backend is linked in.
std::vector<std::string> imageModuleSearchPaths();

}  // namespace ct
