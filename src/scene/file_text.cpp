#include "scene/file_text.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

namespace ct {

std::string FileText::problem(std::string_view what) const {
  const std::string noun = std::string(what);
  switch (status) {
    case Status::Ok: return {};
    case Status::CannotOpen: return "cannot open " + noun + ": " + std::strerror(error);
    case Status::TooLarge: return noun + " is too large (more than " + std::to_string(limit) + " bytes)";
    case Status::ReadError: return "cannot read " + noun + ": " + std::strerror(error);
  }
  return "cannot read " + noun;
}

FileText readFileText(const std::string& path, std::uintmax_t maxBytes) {
  FileText r;
  r.limit = maxBytes;
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  errno = 0;
  const std::unique_ptr<std::FILE, Closer> f(std::fopen(path.c_str(), "rb"));
  if (!f) {
    r.status = FileText::Status::CannotOpen;
    r.error = errno;
    return r;
  }
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);  // a hint: pipes have none
  // One byte more than the file's length, so that the first read also finds the end of the file.
  r.text.resize(static_cast<std::size_t>(ec ? 0 : std::min(size, maxBytes)) + 1);
  constexpr std::size_t kBlock = std::size_t(1) << 20;
  std::size_t length = 0;
  for (;;) {
    const std::size_t want = r.text.size() - length;
    const std::size_t got = std::fread(r.text.data() + length, 1, want, f.get());
    length += got;
    if (length > maxBytes) {
      r.status = FileText::Status::TooLarge;
      r.text.clear();
      return r;
    }
    if (got < want) {  // the end of the file, or an error
      if (std::ferror(f.get())) {
        r.status = FileText::Status::ReadError;
        r.error = errno;
        r.text.clear();
        return r;
      }
      break;
    }
    r.text.resize(r.text.size() + kBlock);
  }
  r.text.resize(length);
  return r;
}

}  // namespace ct
