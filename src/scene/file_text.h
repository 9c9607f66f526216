#pragma once
// Reading a whole text file (scenes, meshes, pbrt files) into one string.

#include <cstdint>
#include <string>

namespace ct {

struct FileText {
  enum class Status { Ok, CannotOpen, TooLarge, ReadError };
  Status status = Status::Ok;
  std::string text;
  int error = 0;  ///< errno of a failed open or read
};

/// The bytes of the file at `path`, at most maxBytes of them (TooLarge past that, also for a
/// file that grows while it is read, or a pipe). The file is read in large blocks into a string
/// sized from its length: through an ostringstream a 21 MB scene spent a quarter of a second in
/// the buffer's regrowth (copies and page faults) before parsing began.
FileText readFileText(const std::string& path, std::uintmax_t maxBytes);

}  // namespace ct
