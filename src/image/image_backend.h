#pragma once
// The seam between ct_image and the code that calls OpenImageIO (oiio_backend.cpp).
// With CT_IMAGE_MODULE=ON (the default) that code is a shared module, curvetrace_oiio.so,
// which image_module.cpp loads with dlopen on first use, so that a process which never
// touches an image never loads OIIO's ~260 shared libraries; with OFF it is linked into
// ct_image. Either way the public functions of image_io.h, image_ops.h and text.h do
// everything that needs no OIIO themselves (checks, temporary files, text layout) and
// call through this table for the rest.
//
// Both sides are built from one tree by one compiler against one libstdc++, so
// std::string, std::vector, std::function and exceptions cross the seam as within one
// program: an ImageError thrown in the module is caught by the caller's catch clauses.
// kImageBackendVersion guards against a module from another build with a different
// table; bump it whenever this file or a type it passes (image_io.h) changes.

#include "image/image_io.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace ct {

/// Version of the ImageBackend table (and of the types it passes).
inline constexpr std::uint32_t kImageBackendVersion = 1;

/// An ink box in pixels, half-open ([xbegin, xend) x [ybegin, yend)), relative to the left
/// end of the text's baseline, y down.
struct TextInk {
  int xbegin = 0;
  int xend = 0;
  int ybegin = 0;
  int yend = 0;

  int width() const { return xend - xbegin; }
  int height() const { return yend - ybegin; }
};

/// A piece of text to draw into a coverage buffer, its baseline's left end at (x, y).
struct TextPiece {
  std::string text;  ///< ASCII (text.cpp has replaced everything else)
  int size = 16;     ///< nominal font height in pixels
  int x = 0;
  int y = 0;
};

/// Runs its argument, the step of a write that creates the file, under the lock of the
/// pending-file registry (pending_files.h); it stays on the caller's side, which owns that
/// registry and the interrupt handling that empties it.
using CreateFileStep = std::function<void(const std::function<void()>&)>;

/// The OIIO operations, as plain function pointers. Every one reports bad input or a failed
/// operation as ImageError (whose message names the file where there is one).
struct ImageBackend {
  std::uint32_t version = 0;  ///< kImageBackendVersion of the build the backend came from
  std::uint32_t size = 0;     ///< sizeof(ImageBackend) in that build

  /// Writes `image` (checked by the caller: non-empty, consistent, with an extension) to
  /// `tempPath`, which has the destination's extension; `path` is the destination, for
  /// messages. `createFile` runs the opening of the file.
  void (*writeImage)(const std::string& tempPath, const std::string& path, const Image& image,
                     const WriteOptions& options, const CreateFileStep& createFile) = nullptr;
  /// Reads every channel of the first subimage as float. `path` exists and has passed the
  /// OpenEXR header check; images above `maxValues` values (or rows of 32 x that) are refused.
  Image (*readImage)(const std::string& path, std::uint64_t maxValues) = nullptr;
  /// A string attribute of the first subimage, "" when absent.
  std::string (*readAttribute)(const std::string& path, const std::string& name) = nullptr;
  /// OIIO's ImageBufAlgo::resize to width x height (both > 0, checked by the caller).
  Image (*resizeImage)(const Image& src, int width, int height) = nullptr;
  /// The ink box of `text` at `size` pixels in the font file `font`.
  TextInk (*measureText)(const std::string& text, int size, const std::string& font) = nullptr;
  /// A width x height one-channel buffer (rows top to bottom): every piece drawn in white
  /// over black, each value the coverage in [0, 1].
  std::vector<float> (*renderTextCoverage)(int width, int height,
                                           const std::vector<TextPiece>& pieces,
                                           const std::string& font) = nullptr;
};

}  // namespace ct

/// The module's one exported symbol: the backend table, never null, valid for the life of
/// the process. Defined in oiio_backend.cpp (in the module, or linked in when CT_IMAGE_MODULE
/// is OFF).
extern "C" const ct::ImageBackend* curvetrace_image_backend();
