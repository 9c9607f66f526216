// OpenEXR header walk; see exr_header_check.h. Layout (OpenEXR file layout document):
// magic 76 2f 31 01, a 4-byte version field (bit 0x1000 = multi-part, 0x400 = long
// names), then headers. A header is a list of attributes, each
//   name '\0'  type name '\0'  int32 size  size bytes of value,
// ended by an empty name (a single '\0'); a multi-part file lists headers until an empty
// header. All integers are little-endian.
#include "image/exr_header_check.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <vector>

namespace ct {

namespace {

constexpr std::array<unsigned char, 4> kMagic{0x76, 0x2f, 0x31, 0x01};
constexpr std::uint32_t kMultiPartBit = 0x1000;
constexpr std::size_t kMaxNameLength = 255;  // long-name files; short names are <= 31
constexpr int kMaxParts = 1 << 16;
// A tile of up to this many values is accepted whatever the image's size.
constexpr std::uint64_t kSmallTileValues = std::uint64_t{1} << 20;
// OpenEXR allocates a few tile buffers at once (two per thread); a tile must leave room.
constexpr std::uint64_t kTileBuffers = 8;

std::int32_t littleInt32(const unsigned char* b) {
  const std::uint32_t u = static_cast<std::uint32_t>(b[0]) | static_cast<std::uint32_t>(b[1]) << 8 |
                          static_cast<std::uint32_t>(b[2]) << 16 | static_cast<std::uint32_t>(b[3]) << 24;
  std::int32_t v;
  std::memcpy(&v, &u, sizeof v);
  return v;
}

/// The size of a value of one of OpenEXR's fixed-size attribute types, -1 for the
/// others (strings, lists, previews, and types this check does not know).
int fixedValueSize(const std::string& type) {
  struct Fixed {
    const char* type;
    int size;
  };
  static constexpr Fixed kFixed[] = {
      {"box2i", 16},        {"box2f", 16},     {"chromaticities", 32}, {"compression", 1}, {"deepImageState", 1},
      {"double", 8},        {"envmap", 1},     {"float", 4},           {"int", 4},         {"keycode", 28},
      {"lineOrder", 1},     {"m33f", 36},      {"m33d", 72},           {"m44f", 64},       {"m44d", 128},
      {"rational", 8},      {"tiledesc", 9},   {"timecode", 8},        {"v2i", 8},         {"v2f", 8},
      {"v2d", 16},          {"v3i", 12},       {"v3f", 12},            {"v3d", 24},
  };
  for (const Fixed& f : kFixed) {
    if (type == f.type) return f.size;
  }
  return -1;
}

class HeaderWalker {
 public:
  HeaderWalker(std::ifstream& in, std::uint64_t fileSize) : m_in(in), m_size(fileSize) {}

  /// A '\0'-terminated string; false (and m_problem) if it runs past the end or too long.
  bool readName(std::string& out, const char* what) {
    out.clear();
    for (;;) {
      const int c = m_in.get();
      if (c == std::char_traits<char>::eof()) return fail(std::string("file ends inside ") + what);
      ++m_pos;
      if (c == 0) return true;
      if (out.size() == kMaxNameLength) return fail(std::string(what) + " longer than 255 bytes");
      out.push_back(static_cast<char>(c));
    }
  }
  bool readBytes(unsigned char* out, std::size_t n, const char* what) {
    if (!m_in.read(reinterpret_cast<char*>(out), static_cast<std::streamsize>(n)))
      return fail(std::string("file ends inside ") + what);
    m_pos += n;
    return true;
  }
  bool skip(std::uint64_t n) {
    m_in.seekg(static_cast<std::streamoff>(n), std::ios::cur);
    m_pos += n;
    return static_cast<bool>(m_in);
  }

  /// One header: false on a problem; `empty` tells an empty header (end of a multi-part list).
  bool header(std::uint64_t maxValues, bool& empty) {
    std::string name, type;
    bool first = true;
    std::int64_t width = 0, height = 0, channels = 0;
    bool haveWindow = false;
    std::int64_t tileWidth = 0, tileHeight = 0;
    bool haveTiles = false;
    for (;;) {
      if (!readName(name, "an attribute name")) return false;
      if (name.empty()) break;
      first = false;
      if (!readName(type, "an attribute type")) return false;
      unsigned char sizeBytes[4];
      if (!readBytes(sizeBytes, 4, "an attribute size")) return false;
      const std::int32_t size = littleInt32(sizeBytes);
      if (size < 0 || m_pos + static_cast<std::uint64_t>(size) > m_size) {
        return fail("attribute '" + name + "' claims " + std::to_string(size) + " bytes at offset " +
                    std::to_string(m_pos) + ", but the file has " + std::to_string(m_size));
      }
      // OpenEXR reads a value of a fixed-size type by its type, whatever size the file
      // states, and the rest of the header from where that leaves it: a float attribute
      // claiming 83 bytes hid a tile description from this walk that OpenEXR then read
      // (fuzz/regressions/image/oom-b749...). So the stated size must be the type's.
      const int fixed = fixedValueSize(type);
      if (fixed >= 0 && size != fixed) {
        return fail("attribute '" + name + "' of type " + type + " has " + std::to_string(size) + " bytes (a " +
                    type + " has " + std::to_string(fixed) + ")");
      }
      if (type == "box2i" && name == "dataWindow") {
        unsigned char b[16];
        if (!readBytes(b, 16, "the data window")) return false;
        width = static_cast<std::int64_t>(littleInt32(b + 8)) - littleInt32(b) + 1;
        height = static_cast<std::int64_t>(littleInt32(b + 12)) - littleInt32(b + 4) + 1;
        haveWindow = true;
      } else if (type == "tiledesc" && name == "tiles") {
        // OpenEXR allocates its tile buffers (several, for its threads) by the tile size
        // stated here, before it reads a pixel: the fuzzer's 774-byte file of a 4x4 image
        // claimed 2x83886082 tiles, and OpenEXR asked for four 1 GB buffers opening it
        // (fuzz/regressions/image/oom-cfd8...). Modes outside the format are refused too,
        // rather than left to whatever the library makes of them.
        unsigned char b[9];
        if (!readBytes(b, 9, "the tile description")) return false;
        tileWidth = littleInt32(b);
        tileHeight = littleInt32(b + 4);
        const int levelMode = b[8] & 0x0f;
        const int roundingMode = b[8] >> 4;
        if (levelMode > 2) {
          return fail("tile description with level mode " + std::to_string(levelMode) +
                      " (0 one level, 1 mipmap, 2 ripmap)");
        }
        if (roundingMode > 1) {
          return fail("tile description with rounding mode " + std::to_string(roundingMode) +
                      " (0 round down, 1 round up)");
        }
        haveTiles = true;
      } else if (type == "int" && name == "chunkCount") {
        // A multi-part file's offset table has this many 8-byte entries, in the file,
        // allocated before they are read.
        unsigned char b[4];
        if (!readBytes(b, 4, "the chunk count")) return false;
        const std::int64_t count = littleInt32(b);
        if (count < 0 || static_cast<std::uint64_t>(count) * 8 > m_size) {
          return fail("a chunk count of " + std::to_string(count) + " (8 bytes each) in a file of " +
                      std::to_string(m_size) + " bytes");
        }
      } else if (type == "chlist") {
        std::vector<unsigned char> list(static_cast<std::size_t>(size));
        if (!readBytes(list.data(), list.size(), "the channel list")) return false;
        // name '\0' then 16 bytes (type, linear flag, reserved, x and y sampling) per
        // channel, ended by an empty name. OpenEXR reads until that empty name, so it must
        // be the list's last byte, not somewhere past the stated size.
        std::size_t i = 0;
        for (; i < list.size() && list[i] != 0; ++channels) {
          while (i < list.size() && list[i] != 0) ++i;
          i += 1 + 16;
        }
        if (i + 1 != list.size()) {
          return fail("attribute '" + name + "': the channel list does not end at its stated " +
                      std::to_string(size) + " bytes");
        }
      } else if (type == "stringvector") {
        // Each string is an int32 length and its bytes; OpenEXR sizes the string by that
        // length before reading it.
        std::vector<unsigned char> list(static_cast<std::size_t>(size));
        if (!readBytes(list.data(), list.size(), "a string vector")) return false;
        for (std::size_t i = 0; i < list.size();) {
          const std::int64_t length = i + 4 <= list.size() ? littleInt32(list.data() + i) : -1;
          if (length < 0 || i + 4 + static_cast<std::uint64_t>(length) > list.size()) {
            return fail("attribute '" + name + "': a string of the string vector runs past its stated " +
                        std::to_string(size) + " bytes");
          }
          i += 4 + static_cast<std::size_t>(length);
        }
      } else if (type == "preview") {
        // Width and height (uint32), then 4 bytes per pixel, allocated by the stated size.
        unsigned char b[8];
        if (size < 8 || !readBytes(b, 8, "a preview image")) {
          return fail("attribute '" + name + "' of type preview has " + std::to_string(size) + " bytes");
        }
        const std::uint64_t w = static_cast<std::uint32_t>(littleInt32(b));
        const std::uint64_t h = static_cast<std::uint32_t>(littleInt32(b + 4));
        if (8 + 4 * w * h != static_cast<std::uint64_t>(size)) {
          return fail("attribute '" + name + "': a " + std::to_string(w) + "x" + std::to_string(h) +
                      " preview image in " + std::to_string(size) + " bytes");
        }
        if (!skip(static_cast<std::uint64_t>(size) - 8)) return fail("file ends inside attribute '" + name + "'");
      } else if (!skip(static_cast<std::uint64_t>(size))) {
        return fail("file ends inside attribute '" + name + "'");
      }
    }
    empty = first;
    const std::uint64_t channelCount = static_cast<std::uint64_t>(channels > 0 ? channels : 1);
    if (haveTiles) {
      if (tileWidth <= 0 || tileHeight <= 0) {
        return fail("tiles of " + std::to_string(tileWidth) + "x" + std::to_string(tileHeight) + " pixels");
      }
      // A tile may be larger than the image (64x64 tiles of a 4x4 image are legal), but
      // not by more than a small allowance, and not near the limit of one read.
      const std::uint64_t tileValues =
          static_cast<std::uint64_t>(tileWidth) * static_cast<std::uint64_t>(tileHeight) * channelCount;
      const std::uint64_t windowValues =
          haveWindow && width > 0 && height > 0
              ? static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height) * channelCount
              : 0;
      const std::uint64_t allowed = std::min(maxValues / kTileBuffers, std::max(windowValues, kSmallTileValues));
      if (tileValues > allowed) {
        return fail("tiles too large to read: " + std::to_string(tileWidth) + "x" + std::to_string(tileHeight) +
                    " with " + std::to_string(channels) + " channels for a " + std::to_string(width) + "x" +
                    std::to_string(height) + " data window (at most " + std::to_string(allowed) +
                    " values per tile)");
      }
    }
    if (haveWindow) {
      if (width <= 0 || height <= 0) {
        return fail("data window of " + std::to_string(width) + "x" + std::to_string(height) + " pixels");
      }
      const std::uint64_t values =
          static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height) * channelCount;
      if (values > maxValues) {
        return fail("image too large to read: " + std::to_string(width) + "x" + std::to_string(height) + " with " +
                    std::to_string(channels) + " channels (at most " + std::to_string(maxValues) + " values)");
      }
      // OpenEXR allocates and clears a line buffer of up to 32 rows (PIZ, PXR24, B44) when
      // the file is opened, before any pixel is read: bound the rows, not only the total.
      constexpr std::uint64_t kRowsPerBlock = 32;
      const std::uint64_t rowValues = static_cast<std::uint64_t>(width) * channelCount;
      if (rowValues * kRowsPerBlock > maxValues) {
        return fail("image rows too wide to read: " + std::to_string(width) + "x" + std::to_string(height) +
                    " with " + std::to_string(channels) + " channels (at most " +
                    std::to_string(maxValues / kRowsPerBlock) + " values per row)");
      }
    }
    return true;
  }

  const std::string& problem() const { return m_problem; }

 private:
  bool fail(std::string message) {
    m_problem = std::move(message);
    return false;
  }

  std::ifstream& m_in;
  std::uint64_t m_size;
  std::uint64_t m_pos = 8;  // after magic and version
  std::string m_problem;
};

}  // namespace

bool hasExrMagic(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::array<unsigned char, 4> head{};
  return in.read(reinterpret_cast<char*>(head.data()), 4) && head == kMagic;
}

std::string checkExrHeaders(const std::string& path, std::uint64_t maxValues) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return "cannot open the file";
  const std::uint64_t size = static_cast<std::uint64_t>(in.tellg());
  in.seekg(0);
  unsigned char start[8];
  if (!in.read(reinterpret_cast<char*>(start), 8)) return "file ends inside the version field";
  if (std::memcmp(start, kMagic.data(), 4) != 0) return "not an OpenEXR file";
  const bool multiPart = (static_cast<std::uint32_t>(littleInt32(start + 4)) & kMultiPartBit) != 0;
  HeaderWalker walker(in, size);
  for (int part = 0; part < kMaxParts; ++part) {
    bool empty = false;
    if (!walker.header(maxValues, empty)) return walker.problem();
    if (!multiPart || empty) return "";
  }
  return "more than " + std::to_string(kMaxParts) + " parts";
}

}  // namespace ct
