#include "image/image_hash.h"

#include <cstdio>
#include <cstring>

namespace ct {

namespace {

// FNV-1a 64-bit parameters (Fowler, Noll, Vo).
constexpr std::uint64_t kOffsetBasis = 0xcbf29ce484222325ULL;
constexpr std::uint64_t kPrime = 0x100000001b3ULL;

void mix(std::uint64_t& h, const void* data, std::size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < bytes; ++i) {
    h ^= p[i];
    h *= kPrime;
  }
}

void mixU32(std::uint64_t& h, std::uint32_t v) {
  // Fixed little-endian order, so the hash does not depend on the host.
  const unsigned char b[4] = {static_cast<unsigned char>(v), static_cast<unsigned char>(v >> 8),
                              static_cast<unsigned char>(v >> 16),
                              static_cast<unsigned char>(v >> 24)};
  mix(h, b, 4);
}

}  // namespace

std::uint64_t imagePixelHash(const Image& image) {
  std::uint64_t h = kOffsetBasis;
  mixU32(h, static_cast<std::uint32_t>(image.width));
  mixU32(h, static_cast<std::uint32_t>(image.height));
  for (const std::string& name : image.channels) {
    mix(h, name.data(), name.size());
    mix(h, "\0", 1);
  }
  for (float v : image.pixels) {
    std::uint32_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    mixU32(h, bits);
  }
  return h;
}

std::string formatImageHash(std::uint64_t hash) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(hash));
  return buf;
}

}  // namespace ct
