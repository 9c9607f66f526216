// The pixel hash: FNV-1a 64 checked against the published test vector and a
// byte-by-byte reimplementation; any change of a value, size or name changes it.

#include "image/image_hash.h"

#include <gtest/gtest.h>

#include <cstring>

namespace {

/// FNV-1a 64 over a byte string, written out from the definition.
std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

std::string le32(std::uint32_t v) {
  std::string s(4, '\0');
  for (int i = 0; i < 4; ++i)
    s[static_cast<std::size_t>(i)] = static_cast<char>((v >> (8 * i)) & 0xff);
  return s;
}

TEST(ImageHash, MatchesFnv1aOfSizeNamesAndFloatBits) {
  EXPECT_EQ(fnv1a("a"), 0xaf63dc4c8601ec8cULL);  // published FNV-1a 64 test vector
  ct::Image img;
  img.width = 2;
  img.height = 1;
  img.channels = {"R", "G"};
  img.pixels = {0.25f, -1.0f, 3.5f, 0.0f};
  std::string bytes = le32(2) + le32(1) + std::string("R\0G\0", 4);
  for (float v : img.pixels) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, 4);
    bytes += le32(bits);
  }
  EXPECT_EQ(ct::imagePixelHash(img), fnv1a(bytes));
  EXPECT_EQ(ct::formatImageHash(0x0123456789abcdefULL), "fnv1a64:0123456789abcdef");

  ct::Image other = img;
  other.pixels[3] = -0.0f;  // a different bit pattern of an equal value
  EXPECT_NE(ct::imagePixelHash(other), ct::imagePixelHash(img));
  other = img;
  other.channels[1] = "B";
  EXPECT_NE(ct::imagePixelHash(other), ct::imagePixelHash(img));
  other = img;
  other.width = 1;
  other.height = 2;
  EXPECT_NE(ct::imagePixelHash(other), ct::imagePixelHash(img));
}

}  // namespace
