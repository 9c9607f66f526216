// Loading the image backend; see image_module.h. CT_IMAGE_MODULE_PATH (the module in the
// build tree) and CT_IMAGE_MODULE_NAME (its file name) are defined by src/image/CMakeLists.txt
// when the backend is a module; without them it is linked in.
#include "image/image_module.h"

#ifdef CT_IMAGE_MODULE_PATH

#include <dlfcn.h>

#include <tbb/parallel_for.h>

#include <atomic>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <mutex>
#include <system_error>
#include <thread>

namespace ct {

namespace {

namespace fs = std::filesystem;

constexpr const char* kEnvVar = "CURVETRACE_IMAGE_MODULE";
constexpr const char* kEntrySymbol = "curvetrace_image_backend";

using EntryFunction = const ImageBackend* (*)();

/// A place to look for the module and why it is on the list (for the error message).
struct Candidate {
  std::string path;
  std::string origin;
};

/// $CURVETRACE_IMAGE_MODULE, null when unset or empty.
const char* moduleFromEnvironment() {
  const char* env = std::getenv(kEnvVar);
  return env && *env ? env : nullptr;
}

std::vector<Candidate> candidates() {
  if (const char* env = moduleFromEnvironment()) {
    // A relative value would make dlopen search the library path instead; anchor it.
    std::error_code ec;
    const fs::path p = fs::absolute(env, ec);
    return {{ec ? std::string(env) : p.string(), std::string("$") + kEnvVar}};
  }
  std::vector<Candidate> out;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path dir = exe.parent_path();
    out.push_back({(dir / CT_IMAGE_MODULE_NAME).string(), "next to the executable"});
    out.push_back(
        {(dir / ".." / "lib" / "curvetrace" / CT_IMAGE_MODULE_NAME).lexically_normal().string(),
         "installed layout"});
  }
  // The build tree's copy last; skipped when an earlier entry names the same file.
  const std::string built = CT_IMAGE_MODULE_PATH;
  bool listed = false;
  for (const Candidate& c : out) listed = listed || c.path == built;
  if (!listed) out.push_back({built, "build tree"});
  return out;
}

/// dlerror() usually starts with the path; the message names it already.
std::string loaderReason(const std::string& path) {
  const char* e = ::dlerror();
  std::string reason = e ? e : "unknown dynamic loader error";
  if (reason.rfind(path + ": ", 0) == 0) reason.erase(0, path.size() + 2);
  return reason;
}

/// Loads one candidate: its backend table, or null with `reason` set. A module that opened
/// but did not fit stays loaded: unloading OIIO's libraries again is not worth the risk.
const ImageBackend* tryLoad(const std::string& path, std::string& reason) {
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    reason = loaderReason(path);
    return nullptr;
  }
  void* symbol = ::dlsym(handle, kEntrySymbol);
  if (!symbol) {
    reason = "not a curvetrace image module: " + loaderReason(path);
    return nullptr;
  }
  const auto entry = reinterpret_cast<EntryFunction>(symbol);
  const ImageBackend* backend = entry();
  if (!backend || backend->version != kImageBackendVersion ||
      backend->size != sizeof(ImageBackend)) {
    reason = "built for image backend version " + std::to_string(backend ? backend->version : 0) +
             " (" + std::to_string(backend ? backend->size : 0) +
             "-byte table), this program needs version " + std::to_string(kImageBackendVersion) +
             " (" + std::to_string(sizeof(ImageBackend)) + " bytes): a module from another build";
    return nullptr;
  }
  return backend;
}

/// The outcome of the process's one load. Never destroyed: a thread may still ask for the
/// backend while static destructors run.
struct LoadState {
  std::once_flag once;
  std::atomic<bool> finished{false};  ///< set (release) after backend/error are final
  const ImageBackend* backend = nullptr;
  std::string error;
};

LoadState& loadState() {
  static LoadState* s = new LoadState;
  return *s;
}

/// Runs once, under std::call_once; records success or the message instead of throwing.
void load(LoadState& s) noexcept {
  try {
    std::string tried;
    for (const Candidate& c : candidates()) {
      std::string reason;
      s.backend = tryLoad(c.path, reason);
      if (s.backend) break;
      tried += (tried.empty() ? "" : "; ") + c.path + " (" + c.origin + "): " + reason;
    }
    if (!s.backend) {
      s.error = std::string("cannot load the image module ") + CT_IMAGE_MODULE_NAME +
                " (OpenImageIO image I/O); tried " + tried;
      if (!moduleFromEnvironment())
        s.error += std::string("; ") + kEnvVar + " may name it (a full path)";
    }
  } catch (const std::exception& e) {
    s.backend = nullptr;
    s.error = std::string("cannot load the image module ") + CT_IMAGE_MODULE_NAME + ": " + e.what();
  }
  s.finished.store(true, std::memory_order_release);
}

const ImageBackend& loadedBackend() {
  LoadState& s = loadState();
  std::call_once(s.once, [&s] { load(s); });
  if (!s.backend) throw ImageError(s.error);
  return *s.backend;
}

/// The preload thread: joined by the first ImageModulePreload destroyed, and at the latest by
/// this object's destructor at exit (static destruction; too late if the load is still
/// running then, see ImageModulePreload, but better than a joinable std::thread's terminate).
struct PreloadThread {
  std::mutex mutex;
  std::thread thread;
  void join() noexcept {
    const std::lock_guard<std::mutex> lock(mutex);
    if (!thread.joinable()) return;
    try {
      thread.join();
    } catch (const std::system_error&) {
      thread.detach();  // cannot happen for a thread that is not this one; never terminate here
    }
  }
  ~PreloadThread() { join(); }
};

PreloadThread& preloadThread() {
  static PreloadThread p;
  return p;
}

/// dlopen holds the dynamic loader's lock for the whole load of OIIO's libraries (0.3-0.5 s),
/// and every other dlopen in the process waits for it. TBB makes some on its first use
/// (libtbbmalloc for its allocator, libirml and libiomp5 for its workers); the commands that
/// preload use TBB (the scene parser, Embree), and their first use of it stood still until the
/// whole module was loaded. So TBB's first use happens here, before the load starts: a few
/// milliseconds that would be spent anyway.
void makeTbbLoadItsLibraries() {
  tbb::parallel_for(0, 1, [](int) {});
}

}  // namespace

const ImageBackend& imageBackend() { return loadedBackend(); }

ImageModulePreload preloadImageModule() {
  PreloadThread& p = preloadThread();
  const std::lock_guard<std::mutex> lock(p.mutex);
  const bool started = p.thread.joinable() || loadState().finished.load(std::memory_order_acquire);
  if (started) return ImageModulePreload(true);
  makeTbbLoadItsLibraries();
  try {
    p.thread = std::thread([] {
      try {
        loadedBackend();
      } catch (const std::exception&) {
        // Reported by the first use (or throwIfImageModuleFailed), on the caller's thread.
      }
    });
  } catch (const std::system_error&) {
    // No thread to spare: the first use loads the module itself.
  }
  return ImageModulePreload(true);
}

ImageModulePreload::~ImageModulePreload() {
  if (m_waits) preloadThread().join();
}

void throwIfImageModuleFailed() {
  const LoadState& s = loadState();
  if (s.finished.load(std::memory_order_acquire) && !s.backend) throw ImageError(s.error);
}

bool imageModuleLoaded() {
  const LoadState& s = loadState();
  return s.finished.load(std::memory_order_acquire) && s.backend;
}

std::vector<std::string> imageModuleSearchPaths() {
  std::vector<std::string> out;
  for (const Candidate& c : candidates()) out.push_back(c.path);
  return out;
}

}  // namespace ct

#else  // the backend is linked in

namespace ct {

const ImageBackend& imageBackend() { return *curvetrace_image_backend(); }
ImageModulePreload preloadImageModule() { return {}; }
ImageModulePreload::~ImageModulePreload() = default;
void throwIfImageModuleFailed() {}
bool imageModuleLoaded() { return true; }
std::vector<std::string> imageModuleSearchPaths() { return {}; }

}  // namespace ct

#endif
