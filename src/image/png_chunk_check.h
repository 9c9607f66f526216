#pragma once
// A structural check of a PNG file's chunk list, run before libpng (through OIIO) reads
// it. libpng allocates a text chunk's stated length before it reads the chunk: a 311-byte
// file whose second tEXt chunk claims 1.8 GB makes it allocate that much, and only then
// find that the file ends. Here every chunk up to IEND must lie inside the file, so such
// files fail at once with a message instead of taking gigabytes.

#include <string>

namespace ct {

/// True when the file starts with the 8-byte PNG signature (whatever its extension).
bool hasPngMagic(const std::string& path);

/// Walks the chunks of the PNG file at `path` up to IEND: "" when each lies inside the
/// file, else what is wrong ("chunk 'tEXt' at offset 153 claims 1816228720 bytes, but
/// the file has 311").
std::string checkPngChunks(const std::string& path);

}  // namespace ct
