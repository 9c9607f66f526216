#pragma once
// Reading a whole text file (scenes, meshes, pbrt files) into one string.

#include <cstdint>
#include <string>
#include <string_view>

namespace ct {

struct FileText {
  enum class Status { Ok, CannotOpen, TooLarge, ReadError };
  Status status = Status::Ok;
  std::string text;
  int error = 0;             ///< errno of a failed open or read
  std::uintmax_t limit = 0;  ///< the maxBytes it was read with

  /// What went wrong, for a message about "<what>" (e.g. "scene file": "cannot open scene
  /// file: No such file or directory"); empty when the read succeeded.
  std::string problem(std::string_view what) const;
};

/// The bytes of the file at `path`, at most maxBytes of them (TooLarge past that, also for a
/// file that grows while it is read, or a pipe). The file is read in large blocks into a string
/// sized from its length; through an ostringstream, and two more copies on the way to the
/// parser, a 21 MB scene took 0.09 s longer to load.
FileText readFileText(const std::string& path, std::uintmax_t maxBytes);

}  // namespace ct
