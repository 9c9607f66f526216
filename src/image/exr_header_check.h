#pragma once
// A structural check of an OpenEXR file's headers, run before OpenEXR reads them.
// OpenEXR 3.1 trusts the sizes a header states: a 700-byte file whose string attribute
// claims 1 GB makes it allocate and fill that gigabyte (minutes under load), and a data
// window of 2^31 x 2^31 pixels makes it allocate offset tables of that size. Here every
// attribute must lie inside the file, and each part's data window times its channels must
// stay within a limit, and a tile description must name a level and rounding mode the
// format has, with tiles within the same limit, so such files fail at once with a message.

#include <cstdint>
#include <string>

namespace ct {

/// True when the file starts with the OpenEXR magic number (whatever its extension).
bool hasExrMagic(const std::string& path);

/// Walks the headers of the OpenEXR file at `path` (every part of a multi-part file):
/// "" when they are sound, else what is wrong ("attribute 'comments' claims 1073741824
/// bytes at offset 137, but the file has 690"). Data windows with more than `maxValues`
/// values (width x height x channels) are reported too.
std::string checkExrHeaders(const std::string& path, std::uint64_t maxValues);

}  // namespace ct
