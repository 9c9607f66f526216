// PNG chunk walk; see png_chunk_check.h. Layout (PNG specification, section 5): the
// signature 89 50 4E 47 0D 0A 1A 0A, then chunks of
//   uint32 length  4-byte type  length bytes of data  uint32 CRC
// with big-endian integers and length at most 2^31 - 1, the last one of type IEND.
// CRCs and chunk order are left to libpng, which reports them as errors without
// allocating; only the sizes decide memory.
#include "image/png_chunk_check.h"

#include <array>
#include <cctype>
#include <cstdint>
#include <fstream>

namespace ct {

namespace {

constexpr std::array<unsigned char, 8> kSignature{0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a};
constexpr std::uint64_t kMaxChunkLength = 0x7fffffffu;
constexpr std::uint64_t kChunkOverhead = 12;  // length, type, CRC

std::uint32_t bigUint32(const unsigned char* b) {
  return static_cast<std::uint32_t>(b[0]) << 24 | static_cast<std::uint32_t>(b[1]) << 16 |
         static_cast<std::uint32_t>(b[2]) << 8 | static_cast<std::uint32_t>(b[3]);
}

/// The type for a message: its four bytes when printable, else their hex codes.
std::string typeName(const unsigned char* t) {
  std::string printable;
  std::string hex;
  bool allPrintable = true;
  static const char* digits = "0123456789abcdef";
  for (int i = 0; i < 4; ++i) {
    allPrintable = allPrintable && std::isprint(t[i]);
    printable.push_back(static_cast<char>(t[i]));
    hex.push_back(digits[t[i] >> 4]);
    hex.push_back(digits[t[i] & 15]);
  }
  return allPrintable ? "'" + printable + "'" : "0x" + hex;
}

}  // namespace

bool hasPngMagic(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::array<unsigned char, 8> head{};
  return in.read(reinterpret_cast<char*>(head.data()), head.size()) && head == kSignature;
}

std::string checkPngChunks(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return "cannot open the file";
  const std::uint64_t size = static_cast<std::uint64_t>(in.tellg());
  const std::string fileHas = ", but the file has " + std::to_string(size);
  std::uint64_t pos = kSignature.size();
  for (;;) {
    unsigned char header[8];
    in.seekg(static_cast<std::streamoff>(pos));
    if (!in.read(reinterpret_cast<char*>(header), sizeof header))
      return "file ends at offset " + std::to_string(pos) + " before the IEND chunk";
    const std::uint64_t length = bigUint32(header);
    const std::string where = "chunk " + typeName(header + 4) + " at offset " + std::to_string(pos);
    if (length > kMaxChunkLength)
      return where + " claims " + std::to_string(length) + " bytes, more than PNG allows (2^31 - 1)";
    if (pos + kChunkOverhead + length > size)
      return where + " claims " + std::to_string(length) + " bytes" + fileHas;
    if (header[4] == 'I' && header[5] == 'E' && header[6] == 'N' && header[7] == 'D') return "";
    pos += kChunkOverhead + length;
  }
}

}  // namespace ct
