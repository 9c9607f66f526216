// Fuzz target: image file bytes -> readImage (OIIO; the format is picked from the
// magic number the way a user's file name would pick it, anything else goes through
// OIIO's try-every-reader path) -> readImageAttribute -> diffImages of the image
// against itself and against a perturbed copy -> the text report, which is the
// whole of `curvetrace diff` except writing the difference images.

#include "fuzz_support.h"

#include "image/diff.h"
#include "image/diff_report.h"
#include "image/image_io.h"

#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

/// The extension a real file with these bytes would most likely have.
const char* extensionFor(const std::uint8_t* d, std::size_t n) {
  if (n >= 4 && d[0] == 0x76 && d[1] == 0x2f && d[2] == 0x31 && d[3] == 0x01) return ".exr";
  if (n >= 4 && d[0] == 0x89 && d[1] == 'P' && d[2] == 'N' && d[3] == 'G') return ".png";
  if (n >= 2 && ((d[0] == 'I' && d[1] == 'I') || (d[0] == 'M' && d[1] == 'M'))) return ".tif";
  if (n >= 2 && d[0] == 0xff && d[1] == 0xd8) return ".jpg";
  return ".img";  // unknown extension: OIIO tries every reader
}

/// A file per process and extension, in a RAM disk when there is one.
std::string scratchPath(const char* ext) {
  const char* dir = std::getenv("CT_FUZZ_TMPDIR");
  if (!dir) dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
  return std::string(dir) + "/ct-fuzz-image-" + std::to_string(getpid()) + ext;
}

bool writeFile(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  // fwrite's buffer must not be null even for zero bytes (an empty input has no buffer).
  const bool ok = size == 0 || std::fwrite(data, 1, size, f) == size;
  return std::fclose(f) == 0 && ok;
}

// The diff's FLIP and noise test are O(pixels); big decoded images only go through
// the reader so that one input cannot take longer than libFuzzer's timeout. This build
// runs FLIP about 100x slower than Release (a 147x147 HDR diff of 14 exposures: 77 s
// against 0.6 s), so the diff gets at most 2^12 values, seen by an observer of 16 pixels
// per degree (FLIP's kernels shrink with it; the code run is the same): the worst case,
// 32 exposures twice, takes 5 s (9 s of CPU) on this machine.
constexpr std::size_t kMaxDiffValues = std::size_t{1} << 12;
constexpr double kFuzzPixelsPerDegree = 16.0;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // 2^24 values (64 MiB of float) keeps one input well inside -rss_limit_mb; bigger
  // headers must be refused by readImage's limit check, which is what is fuzzed then.
  static const bool limited = [] {
    ct::setMaxImageReadValues(std::uint64_t{1} << 24);
    return true;
  }();
  (void)limited;
  const char* ext = extensionFor(data, size);
  const std::string path = scratchPath(ext);
  if (!writeFile(path, data, size)) {
    std::perror(path.c_str());
    std::abort();  // the harness is broken, not the code under test
  }
  ct::fuzz::guarded([&] {
    const ct::Image a = ct::readImage(path);
    (void)ct::readImageAttribute(path, "curvetrace:spp");
    if (a.pixels.size() > kMaxDiffValues) return;
    ct::Image b = a;
    for (std::size_t i = 0; i < b.pixels.size(); i += 7) b.pixels[i] = std::nextafter(b.pixels[i], 2.0f) * 1.5f;
    ct::DiffOptions options;
    options.pixelsPerDegree = kFuzzPixelsPerDegree;
    options.hdrInput = std::strcmp(ext, ".exr") == 0;
    const ct::DiffInputs inputs{"a" + std::string(ext), "b" + std::string(ext)};
    for (const ct::Image* other : {&a, static_cast<const ct::Image*>(&b)}) {
      ct::fuzz::guarded([&] {
        const ct::DiffResult r = ct::diffImages(a, *other, options);
        (void)ct::formatDiffReport(r, options, inputs);
        (void)ct::diffJson(r, options, inputs);
      });
    }
  });
  std::remove(path.c_str());
  return 0;
}
