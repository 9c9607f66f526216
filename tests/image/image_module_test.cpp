// image_module: the OIIO backend as a module loaded with dlopen on first use. The programs
// do not link OpenImageIO (their ELF dynamic sections are read here), the module is mapped
// only once an image is used, the search order, and every way a load can fail: an
// ImageError naming the path and the reason, at the first use, also after a preload.
// Tests that need a process in which nothing has loaded the module yet run their body in a
// fresh child process (a "threadsafe" death test re-executes this binary for it).
#include "image/image_module.h"
#include "image/image_io.h"
#include "image/image_ops.h"
#include "image/text.h"
#include "support/shell_run.h"

#include <gtest/gtest.h>

#include <elf.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace {

using ct::test::readFile;

/// `count` objects of type T at `offset` of the file, bounds-checked.
template <typename T>
std::vector<T> readArray(const std::string& file, std::uint64_t offset, std::uint64_t count) {
  if (offset > file.size() || count > (file.size() - offset) / sizeof(T))
    throw std::runtime_error("ELF structure outside the file");
  std::vector<T> out(count);
  if (count > 0) std::memcpy(out.data(), file.data() + offset, count * sizeof(T));
  return out;
}

/// The DT_NEEDED entries of a 64-bit ELF file, from its SHT_DYNAMIC section and the string
/// table that section links to (what `readelf -d` prints as "Shared library: [...]").
std::vector<std::string> neededLibraries(const fs::path& path) {
  const std::string file = readFile(path);
  const Elf64_Ehdr eh = readArray<Elf64_Ehdr>(file, 0, 1).at(0);
  if (std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0 || eh.e_ident[EI_CLASS] != ELFCLASS64)
    throw std::runtime_error(path.string() + ": not a 64-bit ELF file");
  const std::vector<Elf64_Shdr> sections = readArray<Elf64_Shdr>(file, eh.e_shoff, eh.e_shnum);
  std::vector<std::string> needed;
  for (const Elf64_Shdr& sh : sections) {
    if (sh.sh_type != SHT_DYNAMIC) continue;
    const Elf64_Shdr& strings = sections.at(sh.sh_link);
    for (const Elf64_Dyn& d :
         readArray<Elf64_Dyn>(file, sh.sh_offset, sh.sh_size / sizeof(Elf64_Dyn))) {
      if (d.d_tag == DT_NULL) break;
      if (d.d_tag != DT_NEEDED) continue;
      if (d.d_un.d_val >= strings.sh_size) throw std::runtime_error("DT_NEEDED outside .dynstr");
      needed.emplace_back(file.c_str() + strings.sh_offset + d.d_un.d_val);
    }
  }
  return needed;
}

bool anyContains(const std::vector<std::string>& items, const std::string& part) {
  for (const std::string& s : items)
    if (s.find(part) != std::string::npos) return true;
  return false;
}

/// Whether a file whose path contains `part` is mapped into this process.
bool mapped(const std::string& part) {
  return readFile("/proc/self/maps").find(part) != std::string::npos;
}

/// Runs `body` in a fresh process (this binary re-executed for this test alone) and expects
/// it to return "" (no problem); a problem is printed by the child and shown by the failure.
void inFreshProcess(const std::function<std::string()>& body) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        std::string problem;
        try {
          problem = body();
        } catch (const std::exception& e) {
          problem = std::string("unexpected exception: ") + e.what();
        }
        if (!problem.empty()) std::fprintf(stderr, "PROBLEM: %s\n", problem.c_str());
        std::exit(problem.empty() ? 0 : 1);  // a normal exit: joins a preload thread
      },
      ::testing::ExitedWithCode(0), "");
}

/// A folder of its own per test (and process), removed afterwards.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag)
      : m_path(fs::temp_directory_path() /
               ("ct_image_module_" + tag + "_" + std::to_string(::getpid()))) {
    fs::remove_all(m_path);
    fs::create_directories(m_path);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(m_path, ec);
  }
  fs::path operator/(const std::string& name) const { return m_path / name; }
  const fs::path& path() const { return m_path; }

 private:
  fs::path m_path;
};

/// A 3x2 binary PPM written byte by byte, i.e. an image file made without the backend.
/// Pixel (x, y) = (10x + y, 100 + x, 200 + y) / 255.
fs::path writePpm(const fs::path& p) {
  std::string bytes = "P6\n3 2\n255\n";
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x) {
      bytes += static_cast<char>(10 * x + y);
      bytes += static_cast<char>(100 + x);
      bytes += static_cast<char>(200 + y);
    }
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

/// "" when `image` is the PPM of writePpm.
std::string checkPpm(const ct::Image& image) {
  if (image.width != 3 || image.height != 2 || image.channelCount() != 3) return "wrong PPM size";
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x) {
      const float want[3] = {(10.0f * x + y) / 255.0f, (100.0f + x) / 255.0f,
                             (200.0f + y) / 255.0f};
      for (int c = 0; c < 3; ++c)
        if (std::abs(image.at(x, y, c) - want[c]) > 1e-6f) return "wrong PPM pixel";
    }
  return "";
}

/// The message of the ImageError `fn` throws, or "no ImageError".
std::string imageErrorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const ct::ImageError& e) {
    return e.what();
  }
  return "no ImageError";
}

/// "" when `text` contains every one of `parts`, else which one is missing.
std::string mustContain(const std::string& text, const std::vector<std::string>& parts) {
  for (const std::string& p : parts)
    if (text.find(p) == std::string::npos) return "'" + text + "' lacks '" + p + "'";
  return "";
}

}  // namespace

TEST(ImageModule, ProgramsDoNotLinkOpenImageIOButTheModuleDoes) {
  // This test binary uses ct_image (and so readImage ...) but no OIIO of its own.
  for (const fs::path& exe : {fs::read_symlink("/proc/self/exe"), fs::path(CT_CURVETRACE_EXE)}) {
    const std::vector<std::string> needed = neededLibraries(exe);
    EXPECT_TRUE(anyContains(needed, "libc.so")) << exe;  // the parser finds DT_NEEDED at all
    EXPECT_FALSE(anyContains(needed, "OpenImageIO")) << exe;
  }
  EXPECT_TRUE(anyContains(neededLibraries(CT_IMAGE_MODULE_FILE), "libOpenImageIO"))
      << CT_IMAGE_MODULE_FILE;
}

TEST(ImageModule, LoadedOnFirstUseAndImagesGoThroughIt) {
  inFreshProcess([]() -> std::string {
    if (ct::imageModuleLoaded()) return "loaded before any use";
    if (mapped("OpenImageIO") || mapped("curvetrace_oiio")) return "OIIO mapped before any use";
    const ScratchDir dir("first_use");
    // Functions that need no OIIO leave it alone, even when they fail.
    ct::cropImage(ct::Image{2, 2, {"R"}, {1, 2, 3, 4}}, {0, 0, 1, 1});
    imageErrorOf([&] { ct::readImage((dir / "missing.exr").string()); });
    if (mapped("OpenImageIO")) return "OIIO mapped by a function that needs none";

    ct::Image img{4, 3, {"R", "G", "B", "A"}, {}};
    for (int i = 0; i < 48; ++i) img.pixels.push_back(static_cast<float>(i) / 47.0f);
    ct::writeImage((dir / "a.exr").string(), img, {false, {{"curvetrace:test", "yes"}}});
    if (!ct::imageModuleLoaded()) return "not loaded after a write";
    if (!mapped("curvetrace_oiio") || !mapped("libOpenImageIO"))
      return "module or OIIO not mapped after a write";
    const ct::Image back = ct::readImage((dir / "a.exr").string());
    if (back.pixels != img.pixels || back.channels != img.channels)
      return "EXR round trip changed the image";
    if (ct::readImageAttribute((dir / "a.exr").string(), "curvetrace:test") != "yes")
      return "attribute lost";
    if (std::string p = checkPpm(ct::readImage(writePpm(dir / "a.ppm").string())); !p.empty())
      return p;
    const ct::Image half = ct::resizeImage(img, 2, 2);
    if (half.width != 2 || half.height != 2 || half.channels != img.channels) return "resize";
    return "";
  });
}

TEST(ImageModule, ErrorsThrownInTheModuleAreImageErrors) {
  // Each of these is thrown by oiio_backend.cpp inside the module, and caught here as the
  // type and as its base. (Not a truncated PNG: OIIO's PNG reader leaks a string when it
  // longjmps out of libpng, fuzz/lsan.supp, and LeakSanitizer's fast unwinder does not always
  // see the frame that suppression names when OIIO is dlopen'd.)
  const ScratchDir dir("errors");
  std::string ppm = "P6\n3 2\n255\n";
  ppm += std::string(5, '\x40');  // 5 of the 18 pixel bytes
  std::ofstream(dir / "truncated.ppm", std::ios::binary) << ppm;
  const std::string truncated = (dir / "truncated.ppm").string();
  try {
    ct::readImage(truncated);
    FAIL() << "no exception";
  } catch (const ct::ImageError& e) {
    EXPECT_NE(std::string(e.what()).find(truncated), std::string::npos) << e.what();
  }
  std::ofstream(dir / "noise.img", std::ios::binary) << std::string(300, '\x7f');
  const std::string noise = (dir / "noise.img").string();
  EXPECT_THROW(ct::readImageAttribute(noise, "x"), std::runtime_error);
  ct::TextStyle style;
  style.font = noise;  // exists, but is no font: FreeType fails inside the module
  EXPECT_THROW(ct::measureText("abc", style), ct::ImageError);
}

TEST(ImageModule, SearchOrderIsEnvironmentElseBesideTheExecutableThenInstalledThenBuildTree) {
  ASSERT_EQ(::unsetenv("CURVETRACE_IMAGE_MODULE"), 0);
  const fs::path exeDir = fs::read_symlink("/proc/self/exe").parent_path();
  const std::string name = fs::path(CT_IMAGE_MODULE_FILE).filename().string();
  EXPECT_EQ(name, "curvetrace_oiio.so");
  EXPECT_EQ(ct::imageModuleSearchPaths(),
            (std::vector<std::string>{
                (exeDir / name).string(),
                (exeDir / ".." / "lib" / "curvetrace" / name).lexically_normal().string(),
                CT_IMAGE_MODULE_FILE}));
  // The module sits beside curvetrace, the first place curvetrace looks.
  EXPECT_EQ(fs::path(CT_IMAGE_MODULE_FILE).parent_path(),
            fs::path(CT_CURVETRACE_EXE).parent_path());

  ASSERT_EQ(::setenv("CURVETRACE_IMAGE_MODULE", "/opt/x/m.so", 1), 0);
  EXPECT_EQ(ct::imageModuleSearchPaths(), std::vector<std::string>{"/opt/x/m.so"});
  ASSERT_EQ(::setenv("CURVETRACE_IMAGE_MODULE", "m.so", 1),
            0);  // anchored, not a library-path search
  EXPECT_EQ(ct::imageModuleSearchPaths(),
            std::vector<std::string>{(fs::current_path() / "m.so").string()});
  ASSERT_EQ(::setenv("CURVETRACE_IMAGE_MODULE", "", 1), 0);  // empty = unset
  EXPECT_EQ(ct::imageModuleSearchPaths().size(), 3u);
  ASSERT_EQ(::unsetenv("CURVETRACE_IMAGE_MODULE"), 0);
}

TEST(ImageModule, MissingModuleIsAnImageErrorNamingThePathAtEveryUse) {
  inFreshProcess([]() -> std::string {
    const ScratchDir dir("missing");
    const std::string module = (dir / "no_such_dir" / "curvetrace_oiio.so").string();
    ::setenv("CURVETRACE_IMAGE_MODULE", module.c_str(), 1);
    const std::string ppm = writePpm(dir / "a.ppm").string();
    const std::string first = imageErrorOf([&] { ct::readImage(ppm); });
    if (std::string p =
            mustContain(first, {"cannot load the image module", module, "No such file"});
        !p.empty())
      return p;
    // The same error again, from every entry point; the write leaves no file behind.
    const ct::Image img{1, 1, {"R"}, {0.5f}};
    const std::string target = (dir / "out.png").string();
    if (imageErrorOf([&] { ct::writeImage(target, img); }) != first)
      return "write: another message";
    if (imageErrorOf([&] { ct::resizeImage(img, 2, 2); }) != first)
      return "resize: another message";
    if (imageErrorOf([&] { ct::measureText("x", {}); }) != first) return "text: another message";
    if (imageErrorOf([] { ct::throwIfImageModuleFailed(); }) != first)
      return "throwIfImageModuleFailed";
    if (fs::exists(target) ||
        std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()) != 1)
      return "files left behind";
    return ct::imageModuleLoaded() ? "claims to be loaded" : "";
  });
}

TEST(ImageModule, AFileThatIsNoModuleIsRefusedWithTheLoadersReason) {
  inFreshProcess([]() -> std::string {
    const ScratchDir dir("not_elf");
    const std::string module = (dir / "curvetrace_oiio.so").string();
    std::ofstream(module) << std::string(200, '#')
                          << "\nnot a shared object\n";  // longer than an ELF header
    ::setenv("CURVETRACE_IMAGE_MODULE", module.c_str(), 1);
    const std::string ppm = writePpm(dir / "a.ppm").string();
    return mustContain(imageErrorOf([&] { ct::readImage(ppm); }), {module, "invalid ELF header"});
  });
}

TEST(ImageModule, AModuleOfAnotherVersionIsRefused) {
  inFreshProcess([]() -> std::string {
    ::setenv("CURVETRACE_IMAGE_MODULE", CT_FAKE_IMAGE_MODULE_FILE, 1);
    const ScratchDir dir("version");
    const std::string ppm = writePpm(dir / "a.ppm").string();
    return mustContain(
        imageErrorOf([&] { ct::readImage(ppm); }),
        {CT_FAKE_IMAGE_MODULE_FILE, "version 999", "needs version", "another build"});
  });
}

TEST(ImageModule, UsesWhilePreloadRunsWaitForItFromManyThreads) {
  inFreshProcess([]() -> std::string {
    const ScratchDir dir("concurrent");
    const std::string ppm = writePpm(dir / "a.ppm").string();
    const ct::ImageModulePreload preload = ct::preloadImageModule();
    const ct::ImageModulePreload again = ct::preloadImageModule();  // starts nothing
    std::atomic<int> failures{0};
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) {
      threads.emplace_back([&, t] {
        try {
          if (!checkPpm(ct::readImage(ppm)).empty()) ++failures;
          if (t == 0 && ct::measureText("b_0", {}).width <= 0) ++failures;
        } catch (const std::exception&) {
          ++failures;
        }
      });
    }
    for (std::thread& th : threads) th.join();
    if (failures.load() != 0) return std::to_string(failures.load()) + " uses failed";
    return ct::imageModuleLoaded() ? "" : "not loaded";
  });
}

TEST(ImageModule, APreloadFailureIsReportedAtTheFirstUse) {
  inFreshProcess([]() -> std::string {
    const ScratchDir dir("preload_failure");
    const std::string module = (dir / "absent.so").string();
    ::setenv("CURVETRACE_IMAGE_MODULE", module.c_str(), 1);
    const ct::ImageModulePreload preload = ct::preloadImageModule();
    // The failed load is seen once it has finished, without a use ...
    std::string seen;
    for (int i = 0; i < 2000 && seen.empty(); ++i) {
      try {
        ct::throwIfImageModuleFailed();
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      } catch (const ct::ImageError& e) {
        seen = e.what();
      }
    }
    if (std::string p = mustContain(seen, {"cannot load the image module", module}); !p.empty())
      return p;
    // ... and every use throws it; the process then exits normally.
    const std::string ppm = writePpm(dir / "a.ppm").string();
    return imageErrorOf([&] { ct::readImage(ppm); }) == seen ? "" : "use: another message";
  });
}

TEST(ImageModule, APreloadIsFinishedWhenItsHandleIsDestroyed) {
  // So that a command returning early (a scene error in `batch`) does not exit while the
  // loader is still running OIIO's libraries' constructors, whose static destructors exit()
  // would run concurrently (a crash in libproj's, seen under load).
  inFreshProcess([]() -> std::string {
    { const ct::ImageModulePreload preload = ct::preloadImageModule(); }
    if (!ct::imageModuleLoaded()) return "the handle returned before the load had finished";
    return mapped("libOpenImageIO") ? "" : "OIIO not mapped after the preload";
  });
}
