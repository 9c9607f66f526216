// Image files; see image_io.h. The checks, the limit and the temporary files are here; the
// OpenImageIO calls are in the image backend (image_backend.h, oiio_backend.cpp).
#include "image/image_io.h"

#include "image/exr_header_check.h"
#include "image/image_module.h"
#include "image/pending_files.h"
#include "image/png_chunk_check.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <filesystem>
#include <functional>
#include <system_error>

#include <unistd.h>

namespace ct {

namespace fs = std::filesystem;

int Image::channelIndex(const std::string& name) const {
  for (std::size_t i = 0; i < channels.size(); ++i) {
    if (channels[i] == name) return static_cast<int>(i);
  }
  return -1;
}

namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

/// A unique name beside the destination that keeps its extension, so that OIIO
/// chooses the same writer, and starts with '.' so directory listings hide it.
fs::path temporaryPathFor(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  const fs::path dir = target.parent_path();
  // Built by append: GCC 12 warns falsely (-Wrestrict) on the chained operator+ form.
  std::string name(1, '.');
  name.append(target.stem().string());
  name.append(".ct-tmp-");
  name.append(std::to_string(::getpid()));
  name.append("-");
  name.append(std::to_string(counter.fetch_add(1)));
  name.append(target.extension().string());
  return dir.empty() ? fs::path(name) : dir / name;
}

std::atomic<std::uint64_t> g_maxReadValues{std::uint64_t{1} << 31};

/// OpenEXR and libpng believe the sizes a file states (exr_header_check.h,
/// png_chunk_check.h): check them first. Chosen by content, not extension, because OIIO
/// tries every reader on a file whose extension it does not know.
void rejectBadHeaders(const std::string& path) {
  if (hasExrMagic(path)) {
    const std::string problem = checkExrHeaders(path, g_maxReadValues.load());
    if (!problem.empty()) throw ImageError(path + ": corrupt or unreadable OpenEXR file: " + problem);
  } else if (hasPngMagic(path)) {
    const std::string problem = checkPngChunks(path);
    if (!problem.empty()) throw ImageError(path + ": corrupt or truncated PNG file: " + problem);
  }
}

}  // namespace

std::uint64_t maxImageReadValues() { return g_maxReadValues.load(); }

void setMaxImageReadValues(std::uint64_t values) { g_maxReadValues.store(values); }

void writeImage(const std::string& path, const Image& image, const WriteOptions& options) {
  const int nc = image.channelCount();
  if (image.width <= 0 || image.height <= 0 || nc <= 0) {
    throw ImageError(path + ": cannot write an empty image (" + std::to_string(image.width) + "x" +
                     std::to_string(image.height) + ", " + std::to_string(nc) + " channels)");
  }
  if (image.pixels.size() != static_cast<std::size_t>(image.width) * image.height * nc) {
    throw ImageError(path + ": pixel buffer holds " + std::to_string(image.pixels.size()) +
                     " values, expected " +
                     std::to_string(static_cast<std::size_t>(image.width) * image.height * nc));
  }
  const std::string ext = lowerExtension(path);
  if (ext.empty()) throw ImageError(path + ": no file extension, cannot choose an image format");
  const ImageBackend& backend = imageBackend();
  const fs::path target(path);
  const fs::path temp = temporaryPathFor(target);
  // Registered so that an interrupt ending the process removes it (pending_files.h);
  // removed on every failure path by the destructor. The backend opens the file through
  // the callback, i.e. under the registry's lock.
  PendingFile pending(temp.string());
  backend.writeImage(temp.string(), path, image, options,
                     [&pending](const std::function<void()>& create) { pending.create(create); });

  std::error_code ec;
  pending.commit(target.string(), ec);
  if (ec) throw ImageError(path + ": cannot move finished image into place: " + ec.message());
}

Image readImage(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw ImageError(path + ": no such file");
  if (fs::is_directory(path, ec)) throw ImageError(path + ": is a directory, not an image");
  rejectBadHeaders(path);
  return imageBackend().readImage(path, g_maxReadValues.load());
}

std::string readImageAttribute(const std::string& path, const std::string& name) {
  rejectBadHeaders(path);
  return imageBackend().readAttribute(path, name);
}

}  // namespace ct
