// image_io: round trips through OIIO, atomic writes, errors naming the file.
#include "image/image_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include <sys/stat.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

/// A fresh empty directory per test, removed afterwards.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    m_path = fs::temp_directory_path() / ("ct_image_io_" + tag + "_" + std::to_string(::getpid()));
    fs::remove_all(m_path);
    fs::create_directories(m_path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::permissions(m_path, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(m_path, ec);
  }
  fs::path operator/(const std::string& name) const { return m_path / name; }
  const fs::path& path() const { return m_path; }
  std::size_t entryCount() const {
    return static_cast<std::size_t>(
        std::distance(fs::directory_iterator(m_path), fs::directory_iterator()));
  }

 private:
  fs::path m_path;
};

ct::Image randomImage(int w, int h, std::vector<std::string> channels, unsigned seed, float lo,
                      float hi) {
  ct::Image img;
  img.width = w;
  img.height = h;
  img.channels = std::move(channels);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> dist(lo, hi);
  img.pixels.resize(static_cast<std::size_t>(w) * h * img.channels.size());
  for (float& v : img.pixels) v = dist(rng);
  return img;
}

bool runningAsRoot() { return ::geteuid() == 0; }

}  // namespace

TEST(ImageIo, ExrFloatRoundTripIsExactWithAllChannels) {
  TempDir dir("exrfloat");
  const ct::Image img = randomImage(7, 5, {"R", "G", "B", "A", "Z", "curve_id"}, 1, -3.0f, 1000.0f);
  ct::WriteOptions opt;
  opt.halfFloat = false;
  ct::writeImage((dir / "a.exr").string(), img, opt);
  const ct::Image back = ct::readImage((dir / "a.exr").string());
  ASSERT_EQ(back.width, 7);
  ASSERT_EQ(back.height, 5);
  ASSERT_EQ(back.channelCount(), 6);
  // OpenEXR stores channels sorted by name; compare through the names.
  for (const std::string& name : img.channels) {
    const int ci = img.channelIndex(name);
    const int cb = back.channelIndex(name);
    ASSERT_GE(cb, 0) << name;
    for (int y = 0; y < 5; ++y)
      for (int x = 0; x < 7; ++x)
        EXPECT_EQ(back.at(x, y, cb), img.at(x, y, ci)) << name << " " << x << "," << y;
  }
}

TEST(ImageIo, ExrHalfRoundTripWithinHalfPrecision) {
  TempDir dir("exrhalf");
  const ct::Image img = randomImage(4, 3, {"R", "G", "B"}, 2, 0.0f, 4.0f);
  ct::writeImage((dir / "h.exr").string(), img);
  const ct::Image back = ct::readImage((dir / "h.exr").string());
  for (std::size_t i = 0; i < img.pixels.size(); ++i) {
    // half has an 11-bit significand: relative error <= 2^-11.
    EXPECT_NEAR(back.pixels[i], img.pixels[i], std::abs(img.pixels[i]) * (1.0f / 2048.0f) + 1e-7f);
    EXPECT_NE(back.pixels[i], img.pixels[i] + 1.0f);
  }
}

TEST(ImageIo, PngIsEightBitOfFirstFourChannels) {
  TempDir dir("png");
  ct::Image img = randomImage(6, 4, {"R", "G", "B", "A", "Z"}, 3, -0.2f, 1.2f);
  ct::writeImage((dir / "p.png").string(), img);
  const ct::Image back = ct::readImage((dir / "p.png").string());
  ASSERT_EQ(back.channelCount(), 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 6; ++x)
      for (int c = 0; c < 4; ++c) {
        const float v = std::clamp(img.at(x, y, c), 0.0f, 1.0f);
        // 8-bit quantization: nearest of 256 levels, independently computed here.
        const float expected = std::round(v * 255.0f) / 255.0f;
        EXPECT_NEAR(back.at(x, y, c), expected, 0.5f / 255.0f + 1e-6f) << x << "," << y << "," << c;
      }
}

TEST(ImageIo, MetadataRoundTripsInExrAndPng) {
  TempDir dir("meta");
  const ct::Image img = randomImage(2, 2, {"R", "G", "B"}, 4, 0.0f, 1.0f);
  ct::WriteOptions opt;
  opt.metadata = {{"curvetrace:spp", "16"}, {"curvetrace:isa", "AVX2"}};
  ct::writeImage((dir / "m.exr").string(), img, opt);
  ct::writeImage((dir / "m.png").string(), img, opt);
  for (const char* name : {"m.exr", "m.png"}) {
    EXPECT_EQ(ct::readImageAttribute((dir / name).string(), "curvetrace:spp"), "16") << name;
    EXPECT_EQ(ct::readImageAttribute((dir / name).string(), "curvetrace:isa"), "AVX2") << name;
    EXPECT_EQ(ct::readImageAttribute((dir / name).string(), "curvetrace:absent"), "") << name;
  }
}

TEST(ImageIo, WriteLeavesNoTemporaryFiles) {
  TempDir dir("notemp");
  const ct::Image img = randomImage(3, 3, {"R", "G", "B"}, 5, 0.0f, 1.0f);
  ct::writeImage((dir / "x.exr").string(), img);
  ct::writeImage((dir / "x.png").string(), img);
  ct::writeImage((dir / "x.exr").string(), img);  // overwrite in place
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir.path()))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"x.exr", "x.png"}));
}

TEST(ImageIo, FailedWriteLeavesOldFileAndNoDebris) {
  TempDir dir("failwrite");
  const ct::Image good = randomImage(3, 3, {"R", "G", "B"}, 6, 0.0f, 1.0f);
  const std::string target = (dir / "keep.exr").string();
  ct::writeImage(target, good);
  const auto sizeBefore = fs::file_size(target);
  ct::Image bad = good;
  bad.pixels.pop_back();  // inconsistent buffer: rejected before anything is written
  EXPECT_THROW(ct::writeImage(target, bad), ct::ImageError);
  EXPECT_EQ(fs::file_size(target), sizeBefore);
  EXPECT_EQ(ct::readImage(target).pixels.size(), good.pixels.size());
  EXPECT_EQ(dir.entryCount(), 1u);
  // Unknown extension: no writer, nothing created.
  EXPECT_THROW(ct::writeImage((dir / "x.nosuchformat").string(), good), ct::ImageError);
  EXPECT_EQ(dir.entryCount(), 1u);
}

TEST(ImageIo, UnwritableDirectoryThrowsNamingFileAndCreatesNothing) {
  TempDir dir("ro");
  const fs::path sub = dir / "ro";
  fs::create_directories(sub);
  fs::permissions(sub, fs::perms::owner_read | fs::perms::owner_exec, fs::perm_options::replace);
  const ct::Image img = randomImage(3, 3, {"R", "G", "B"}, 7, 0.0f, 1.0f);
  const std::string target = (sub / "out.exr").string();
  if (runningAsRoot()) {
    // root ignores permission bits; a missing directory is unwritable for everyone.
    const std::string missing = (dir / "missing" / "out.exr").string();
    try {
      ct::writeImage(missing, img);
      FAIL() << "expected ImageError";
    } catch (const ct::ImageError& e) {
      EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(dir / "missing"));
  } else {
    try {
      ct::writeImage(target, img);
      FAIL() << "expected ImageError";
    } catch (const ct::ImageError& e) {
      EXPECT_NE(std::string(e.what()).find(target), std::string::npos) << e.what();
    }
    fs::permissions(sub, fs::perms::owner_all, fs::perm_options::replace);
    EXPECT_TRUE(fs::is_empty(sub));
  }
}

TEST(ImageIo, RenameFailureRemovesTemporary) {
  // The destination is a non-empty directory: writing the temp works, the rename
  // fails, and the temporary must be cleaned up.
  TempDir dir("renamefail");
  fs::create_directories(dir / "blocker.exr" / "inside");
  const ct::Image img = randomImage(3, 3, {"R", "G", "B"}, 8, 0.0f, 1.0f);
  EXPECT_THROW(ct::writeImage((dir / "blocker.exr").string(), img), ct::ImageError);
  EXPECT_EQ(dir.entryCount(), 1u);
}

TEST(ImageIo, MissingTruncatedAndNonImageFilesThrowNamingFile) {
  TempDir dir("badread");
  const ct::Image img = randomImage(64, 64, {"R", "G", "B", "A"}, 9, 0.0f, 1.0f);
  const std::string full = (dir / "full.exr").string();
  ct::WriteOptions opt;
  opt.halfFloat = false;
  ct::writeImage(full, img, opt);
  const auto size = fs::file_size(full);
  const std::string truncated = (dir / "trunc.exr").string();
  {
    std::ifstream in(full, std::ios::binary);
    std::string bytes(size, '\0');
    in.read(bytes.data(), static_cast<std::streamsize>(size));
    std::ofstream out(truncated, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(size / 2));
  }
  const std::string text = (dir / "notes.png").string();
  std::ofstream(text) << "this is not an image\n";
  const std::string missing = (dir / "missing.exr").string();
  for (const std::string& p : {truncated, text, missing}) {
    try {
      (void)ct::readImage(p);
      ADD_FAILURE() << "expected ImageError for " << p;
    } catch (const ct::ImageError& e) {
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
  }
}

TEST(ImageIo, ChannelIndexFindsNames) {
  ct::Image img;
  img.channels = {"R", "G", "B", "variance.R"};
  EXPECT_EQ(img.channelIndex("B"), 2);
  EXPECT_EQ(img.channelIndex("variance.R"), 3);
  EXPECT_EQ(img.channelIndex("Z"), -1);
}

TEST(ImageIo, RowsTooWideForA32RowDecodeBlockAreRefusedBeforeReading) {
  // 200 x 2 x 3 = 1200 values, far under the limits below; but a decoder block of 32 rows
  // of this width is 200 * 3 * 32 = 19200 values, which is what the row check bounds.
  TempDir dir("wide");
  const std::string path = (dir / "wide.exr").string();
  ct::writeImage(path, randomImage(200, 2, {"R", "G", "B"}, 9, 0.0f, 1.0f));
  const std::uint64_t saved = ct::maxImageReadValues();
  ct::setMaxImageReadValues(200 * 3 * 32 - 1);
  try {
    (void)ct::readImage(path);
    ADD_FAILURE() << "a row of 600 values read with a limit of 599 per row";
  } catch (const ct::ImageError& e) {
    EXPECT_NE(std::string(e.what()).find("rows too wide"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("200x2"), std::string::npos) << e.what();
  }
  ct::setMaxImageReadValues(200 * 3 * 32);
  EXPECT_EQ(ct::readImage(path).width, 200);
  ct::setMaxImageReadValues(saved);
}

namespace {

std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

void putBigEndian32(std::string& bytes, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) bytes[at + i] = static_cast<char>(v >> (24 - 8 * i) & 0xff);
}

std::string readError(const std::string& path) {
  try {
    (void)ct::readImage(path);
  } catch (const ct::ImageError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ImageIo, PngChunkClaimingMoreThanTheFileIsRefusedBeforeLibpngAllocatesIt) {
  // libpng allocates a text chunk's stated length before reading it: the fuzzer's
  // 311-byte file claimed 1.8 GB (fuzz/regressions/image/oom-9a44...). The same lie is
  // planted here in a PNG we wrote, in its metadata's tEXt chunk.
  TempDir dir("pngchunk");
  ct::WriteOptions opt;
  opt.metadata = {{"curvetrace:spp", "16"}};
  const std::string good = (dir / "good.png").string();
  ct::writeImage(good, randomImage(4, 3, {"R", "G", "B"}, 11, 0.0f, 1.0f), opt);
  const std::string bytes = fileBytes(good);
  const std::size_t text = bytes.find("tEXt");
  ASSERT_NE(text, std::string::npos) << "the metadata was not written as a tEXt chunk";
  ASSERT_GE(text, 12u);

  std::string lying = bytes;
  putBigEndian32(lying, text - 4, 0x6c417370u);
  // Both a .png name and an unknown extension (OIIO then tries every reader) are checked.
  for (const char* name : {"lying.png", "lying.img"}) {
    const std::string path = (dir / name).string();
    writeBytes(path, lying);
    const std::string message = readError(path);
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find("chunk 'tEXt' at offset " + std::to_string(text - 4) + " claims 1816228720 bytes"),
              std::string::npos) << message;
    EXPECT_NE(message.find("the file has " + std::to_string(bytes.size())), std::string::npos) << message;
  }
  // Over PNG's own limit of 2^31 - 1 is said so.
  std::string over = bytes;
  putBigEndian32(over, text - 4, 0x80000000u);
  writeBytes((dir / "over.png").string(), over);
  EXPECT_NE(readError((dir / "over.png").string()).find("more than PNG allows"), std::string::npos);

  // A file cut inside its image data is truncated, not silently short.
  const std::size_t idat = bytes.find("IDAT");
  ASSERT_NE(idat, std::string::npos);
  writeBytes((dir / "cut.png").string(), bytes.substr(0, idat + 6));
  EXPECT_NE(readError((dir / "cut.png").string()).find("corrupt or truncated PNG file: chunk 'IDAT'"),
            std::string::npos) << readError((dir / "cut.png").string());

  // Bytes after IEND are outside the chunk list: the file still reads, metadata included.
  writeBytes((dir / "tail.png").string(), bytes + std::string(64, '\xff'));
  EXPECT_EQ(ct::readImage((dir / "tail.png").string()).width, 4);
  EXPECT_EQ(ct::readImageAttribute((dir / "tail.png").string(), "curvetrace:spp"), "16");
  EXPECT_EQ(ct::readImageAttribute(good, "curvetrace:spp"), "16");
}

TEST(ImageIo, ExrAttributeClaimingMoreThanTheFileIsRefused) {
  TempDir dir("exrattr");
  ct::WriteOptions opt;
  opt.metadata = {{"curvetrace:isa", "AVX2"}};
  const std::string good = (dir / "good.exr").string();
  ct::writeImage(good, randomImage(4, 3, {"R", "G", "B"}, 12, 0.0f, 1.0f), opt);
  std::string bytes = fileBytes(good);
  const std::string attribute("curvetrace:isa\0string\0", 22);
  const std::size_t at = bytes.find(attribute);
  ASSERT_NE(at, std::string::npos);
  const std::size_t sizeAt = at + attribute.size();
  // EXR sizes are little-endian.
  for (int i = 0; i < 4; ++i) bytes[sizeAt + i] = static_cast<char>(0x40000000u >> (8 * i) & 0xff);
  const std::string path = (dir / "lying.exr").string();
  writeBytes(path, bytes);
  const std::string message = readError(path);
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("attribute 'curvetrace:isa' claims 1073741824 bytes"), std::string::npos) << message;
  try {
    (void)ct::readImageAttribute(path, "curvetrace:isa");
    ADD_FAILURE() << "the attribute of a lying header was read";
  } catch (const ct::ImageError& e) {
    EXPECT_NE(std::string(e.what()).find("claims"), std::string::npos) << e.what();
  }
}

TEST(ImageIo, ExrTileDescriptionOutsideTheFormatIsRefusedBeforeOpenExrReadsIt) {
  // The image fuzzer's 774-byte tiled EXR (a 4x4 checker in 2x2 tiles, written by oiiotool)
  // with its tile height mutated to 83886082: OpenEXR allocated four 1 GB tile buffers
  // opening it, OpenImageIO another 2 GB.
  const std::string found = std::string(CT_SOURCE_DIR) +
                            "/fuzz/regressions/image/oom-cfd8d95391f8e410c0010ae5cbcd6b97ae871bc9";
  const std::string bytes = fileBytes(found);
  const std::string attribute("tiles\0tiledesc\0\x09\0\0\0", 19);
  const std::size_t at = bytes.find(attribute);
  ASSERT_NE(at, std::string::npos);
  const std::size_t desc = at + attribute.size();  // x size, y size (int32 LE), mode byte
  ASSERT_EQ(bytes.substr(desc, 9), std::string("\x02\0\0\0\x02\0\0\x05\0", 9)) << "not the input the fuzzer found";

  TempDir dir("exrtiles");
  auto variant = [&](const std::string& name, auto edit) {
    std::string b = bytes;
    edit(b);
    const std::string path = (dir / name).string();
    writeBytes(path, b);
    return path;
  };
  auto put32 = [](std::string& b, std::size_t pos, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b[pos + i] = static_cast<char>(v >> (8 * i) & 0xff);
  };
  auto expectRefused = [&](const std::string& path, const std::string& why) {
    const std::string message = readError(path);
    EXPECT_NE(message.find(path + ": corrupt or unreadable OpenEXR file: "), std::string::npos) << message;
    EXPECT_NE(message.find(why), std::string::npos) << message;
  };

  expectRefused(variant("found.exr", [](std::string&) {}),
                "tiles too large to read: 2x83886082 with 3 channels for a 4x4 data window "
                "(at most 1048576 values per tile)");
  expectRefused(variant("zero.exr", [&](std::string& b) { put32(b, desc, 0); }), "tiles of 0x83886082 pixels");
  auto fixed = [&](std::string& b) { put32(b, desc + 4, 2); };
  expectRefused(variant("level.exr", [&](std::string& b) { fixed(b); b[desc + 8] = '\x05'; }),
                "tile description with level mode 5 (0 one level, 1 mipmap, 2 ripmap)");
  expectRefused(variant("rounding.exr", [&](std::string& b) { fixed(b); b[desc + 8] = '\x20'; }),
                "tile description with rounding mode 2 (0 round down, 1 round up)");

  // The controls: the tile height put back reads as the 4x4 checker oiiotool drew (with
  // either rounding mode, which one level does not use), so the check refuses the lies and
  // nothing else; a 1024x1024 tile of a 4x4 image is within the allowance.
  for (const char mode : {'\x00', '\x10'}) {
    const std::string path = variant(std::string("mode") + std::to_string(int(mode)) + ".exr", [&](std::string& b) {
      fixed(b);
      b[desc + 8] = mode;
    });
    const ct::Image image = ct::readImage(path);
    ASSERT_EQ(image.width, 4);
    ASSERT_EQ(image.height, 4);
    ASSERT_EQ(image.channels.size(), 3u);
    for (int y = 0; y < 4; ++y) {
      for (int x = 0; x < 4; ++x) {
        const float expected = ((x / 2 + y / 2) % 2 == 0) ? image.at(0, 0, 0) : image.at(2, 0, 0);
        for (int c = 0; c < 3; ++c) EXPECT_EQ(image.at(x, y, c), expected) << x << "," << y << "," << c;
      }
    }
    EXPECT_NE(image.at(0, 0, 0), image.at(2, 0, 0)) << "not a checker";
  }
  // The allowance for tiles larger than the image is 2^20 values: 512x512 tiles of three
  // channels pass this check (OpenEXR then fails on the 2x2 tiles the data was written in,
  // with its own message), 1024x1024 do not.
  auto square = [&](std::uint32_t side) {
    return variant("square" + std::to_string(side) + ".exr", [&](std::string& b) {
      put32(b, desc, side);
      put32(b, desc + 4, side);
    });
  };
  const std::string within = square(512);
  EXPECT_EQ(readError(within).find("tiles too large"), std::string::npos) << readError(within);
  expectRefused(square(1024), "tiles too large to read: 1024x1024 with 3 channels");
}

namespace {

/// `bytes` (an EXR we wrote) with one attribute added at the start of its header and the
/// offset table moved by as much, so that the file stays readable when the value is sound.
std::string withExrAttribute(const std::string& bytes, const std::string& name, const std::string& type,
                             const std::string& value, std::int64_t statedSize = -1) {
  auto get64 = [&](std::size_t pos) {
    std::uint64_t v = 0;
    for (int i = 7; i >= 0; --i) v = v << 8 | static_cast<unsigned char>(bytes[pos + i]);
    return v;
  };
  // The header ends with an empty name after the last attribute: walk it like the spec.
  std::size_t p = 8;
  for (;;) {
    const std::size_t nameEnd = bytes.find('\0', p);
    if (nameEnd == p) break;
    const std::size_t typeEnd = bytes.find('\0', nameEnd + 1);
    std::uint32_t size = 0;
    for (int i = 3; i >= 0; --i) size = size << 8 | static_cast<unsigned char>(bytes[typeEnd + 1 + i]);
    p = typeEnd + 5 + size;
  }
  const std::size_t table = p + 1;
  const std::size_t chunks = (get64(table) - table) / 8;  // the first chunk follows the table
  std::string attribute = name + '\0' + type + '\0';
  const std::uint32_t size = statedSize >= 0 ? static_cast<std::uint32_t>(statedSize) : static_cast<std::uint32_t>(value.size());
  for (int i = 0; i < 4; ++i) attribute.push_back(static_cast<char>(size >> (8 * i) & 0xff));
  attribute += value;
  std::string out = bytes.substr(0, 8) + attribute + bytes.substr(8);
  for (std::size_t c = 0; c < chunks; ++c) {
    const std::size_t at = table + attribute.size() + 8 * c;
    const std::uint64_t moved = get64(table + 8 * c) + attribute.size();
    for (int i = 0; i < 8; ++i) out[at + i] = static_cast<char>(moved >> (8 * i) & 0xff);
  }
  return out;
}

std::string le32(std::uint32_t v) {
  std::string s;
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>(v >> (8 * i) & 0xff));
  return s;
}

}  // namespace

TEST(ImageIo, ExrAttributeValuesAreCheckedTheWayOpenExrReadsThem) {
  TempDir dir("exrvalues");
  const std::string good = (dir / "good.exr").string();
  const ct::Image written = randomImage(4, 3, {"R", "G", "B"}, 13, 0.0f, 1.0f);
  ct::writeImage(good, written);
  const std::string bytes = fileBytes(good);
  int n = 0;
  auto file = [&](const std::string& b) {
    const std::string path = (dir / ("v" + std::to_string(n++) + ".exr")).string();
    writeBytes(path, b);
    return path;
  };
  auto expectRefused = [&](const std::string& path, const std::string& why) {
    const std::string message = readError(path);
    EXPECT_NE(message.find(path + ": corrupt or unreadable OpenEXR file: " + why), std::string::npos) << message;
  };
  auto expectReads = [&](const std::string& path) {
    try {
      const ct::Image image = ct::readImage(path);
      EXPECT_EQ(image.width, 4);
      EXPECT_EQ(image.pixels, ct::readImage(good).pixels);
    } catch (const ct::ImageError& e) {
      ADD_FAILURE() << e.what();
    }
  };

  // The controls: sound values of each kind checked read back as the image written.
  expectReads(file(withExrAttribute(bytes, "ct:f", "float", le32(0x3f800000u))));
  expectReads(file(withExrAttribute(bytes, "ct:names", "stringvector", le32(2) + "ab" + le32(3) + "cde" + le32(0))));
  expectReads(file(withExrAttribute(bytes, "ct:preview", "preview", le32(2) + le32(1) + std::string(8, '\x7f'))));

  // The image fuzzer's file: a float that claims 83 bytes, hiding a tile description
  // from a walk that trusts sizes while OpenEXR, reading 4, went on to read it.
  const std::string found = std::string(CT_SOURCE_DIR) +
                            "/fuzz/regressions/image/oom-b74974a6e119e1383b013f8bcdb8d8357988f754";
  const std::string copy = file(fileBytes(found));
  expectRefused(copy, "attribute 'screenWindowWidth' of type float has 83 bytes (a float has 4)");

  expectRefused(file(withExrAttribute(bytes, "ct:f", "float", le32(1) + le32(2))),
                "attribute 'ct:f' of type float has 8 bytes (a float has 4)");
  expectRefused(file(withExrAttribute(bytes, "ct:names", "stringvector", le32(2) + "ab" + le32(0x40000000u) + "cde")),
                "attribute 'ct:names': a string of the string vector runs past its stated 13 bytes");
  expectRefused(file(withExrAttribute(bytes, "ct:preview", "preview", le32(1000) + le32(1000) + std::string(8, 'x'))),
                "attribute 'ct:preview': a 1000x1000 preview image in 16 bytes");
  expectRefused(file(withExrAttribute(bytes, "chunkCount", "int", le32(0x10000000u))),
                "a chunk count of 268435456 (8 bytes each) in a file of ");

  // A channel list whose end marker is gone: OpenEXR would read channels past it.
  std::string open = bytes;
  const std::string channels("channels\0chlist\0", 16);
  const std::size_t at = open.find(channels);
  ASSERT_NE(at, std::string::npos);
  std::uint32_t size = 0;
  for (int i = 3; i >= 0; --i) size = size << 8 | static_cast<unsigned char>(open[at + channels.size() + i]);
  const std::size_t last = at + channels.size() + 4 + size - 1;
  ASSERT_EQ(open[last], '\0');
  open[last] = 'X';
  expectRefused(file(open), "attribute 'channels': the channel list does not end at its stated " +
                                std::to_string(size) + " bytes");
}
