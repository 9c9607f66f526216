// readFileText: whole files byte for byte, files without a size (procfs, devices) read to
// their end, and the size limit, open and read errors reported as such.

#include "scene/file_text.h"

#include <gtest/gtest.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <unistd.h>

namespace fs = std::filesystem;
using ct::FileText;
using ct::readFileText;

namespace {

fs::path tempFile(const std::string& name, const std::string& bytes) {
  const fs::path p = fs::temp_directory_path() / ("ct_file_text_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return p;
}

std::string randomBytes(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(rng() & 0xFF);
  return s;
}

}  // namespace

TEST(FileText, ReadsEveryByteOfSmallEmptyAndMultiBlockFiles) {
  // 3 MiB + 7 bytes spans several of the reader's 1 MiB blocks should the size hint be off.
  for (const std::size_t n : {std::size_t(0), std::size_t(1), std::size_t(4096), (std::size_t(3) << 20) + 7}) {
    const std::string bytes = randomBytes(n, static_cast<unsigned>(n));  // NULs and all
    const fs::path p = tempFile("bytes" + std::to_string(n), bytes);
    const FileText f = readFileText(p.string(), std::size_t(64) << 20);
    EXPECT_EQ(f.status, FileText::Status::Ok) << n;
    EXPECT_EQ(f.text.size(), n);
    EXPECT_TRUE(f.text == bytes) << "content of a " << n << "-byte file";
    fs::remove(p);
  }
}

TEST(FileText, FilesWithoutASizeAreReadToTheirEnd) {
  // procfs reports size 0 for files that have content: the size is only a hint.
  ASSERT_EQ(fs::file_size("/proc/self/status"), 0u);
  const FileText f = readFileText("/proc/self/status", 1 << 20);
  ASSERT_EQ(f.status, FileText::Status::Ok);
  EXPECT_NE(f.text.find("Name:"), std::string::npos);
  EXPECT_EQ(f.text.back(), '\n');
}

TEST(FileText, TheLimitHoldsForFilesAndEndlessStreams) {
  const std::string bytes(1000, 'x');
  const fs::path p = tempFile("limit", bytes);
  EXPECT_EQ(readFileText(p.string(), 1000).status, FileText::Status::Ok);
  const FileText over = readFileText(p.string(), 999);
  EXPECT_EQ(over.status, FileText::Status::TooLarge);
  EXPECT_TRUE(over.text.empty());
  EXPECT_EQ(over.problem("scene file"), "scene file is too large (more than 999 bytes)");
  fs::remove(p);
  // A character device has no size and no end: reading stops at the limit.
  const FileText endless = readFileText("/dev/zero", std::size_t(3) << 20);
  EXPECT_EQ(endless.status, FileText::Status::TooLarge);
}

TEST(FileText, OpenAndReadErrorsCarryErrno) {
  const FileText missing = readFileText("/nonexistent/ct_no_such_file.json", 1 << 20);
  EXPECT_EQ(missing.status, FileText::Status::CannotOpen);
  EXPECT_EQ(missing.error, ENOENT);
  EXPECT_EQ(missing.problem("mesh file"), "cannot open mesh file: No such file or directory");
  // A directory opens but cannot be read.
  const FileText dir = readFileText(fs::temp_directory_path().string(), 1 << 20);
  EXPECT_EQ(dir.status, FileText::Status::ReadError);
  EXPECT_EQ(dir.error, EISDIR);
  EXPECT_EQ(dir.problem("the file"), "cannot read the file: Is a directory");
  EXPECT_EQ(readFileText("/proc/self/status", 1 << 20).problem("x"), "");
}
