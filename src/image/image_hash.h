#pragma once
// A fingerprint of an image's pixel data (not of its file bytes, which also hold
// metadata): FNV-1a, 64 bit, over the size, the channel names and the bit
// patterns of the float values. Equal hashes mean bit-identical pixels.

#include "image/image_io.h"

#include <cstdint>
#include <string>

namespace ct {

/// FNV-1a 64 of width, height, channel names and pixel values (as IEEE bit patterns).
std::uint64_t imagePixelHash(const Image& image);

/// "fnv1a64:" followed by the hash as 16 lower-case hex digits.
std::string formatImageHash(std::uint64_t hash);

}  // namespace ct
