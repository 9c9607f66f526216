// `curvetrace render` of a big scene file starts itself again with glibc's heap on
// transparent huge pages (src/cli/huge_pages.h). Observed from outside: the summary reports
// the huge pages the process holds (from /proc/self/smaps_rollup), the image is the one
// rendered without them byte for byte, and a small scene, or a GLIBC_TUNABLES that already
// chooses, is left alone.
#include "cli/huge_pages.h"
#include "image/image_io.h"
#include "support/shell_run.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

namespace fs = std::filesystem;

namespace {

using ct::test::shellQuote;

/// Whether this kernel gives huge pages to a heap that asks (the case the restart is for).
bool hugePagesOnRequest() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  return std::getline(in, line) && line.find("[madvise]") != std::string::npos;
}

class HugePagesCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!CT_HUGE_PAGE_RESTART) GTEST_SKIP() << "built without the restart (a sanitizer's heap, or not glibc 2.35+)";
    if (!hugePagesOnRequest()) GTEST_SKIP() << "transparent huge pages are not given on request here";
    m_dir = ct::test::freshTestDir("ct_huge_pages_");
    // A 512x512 film is a few MiB of heap that lives to the summary. The big file is the same
    // scene padded with white space past the restart's threshold.
    const std::string scene = R"({
      "camera": {"type": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0], "height": 2},
      "film": {"resolution": [512, 512], "spp": 1},
      "integrator": {"type": "debug", "debug": "normal"},
      "curves": [{"type": "bezier", "points": [[-1, 0, 0], [-0.3, 1, 0], [0.3, -1, 0], [1, 0, 0]], "radius": 0.1}]
    })";
    std::ofstream(m_dir / "small.json") << scene;
    std::ofstream big(m_dir / "big.json");
    big << scene << std::string(ct::cli::kHugePageSceneBytes, ' ') << "\n";
  }
  void TearDown() override {
    if (!m_dir.empty()) fs::remove_all(m_dir);
  }

  ct::test::ShellResult render(const std::string& env, const std::string& scene, const std::string& out) const {
    return ct::test::runShell("env -u GLIBC_TUNABLES " + env + " " + shellQuote(CT_CURVETRACE_EXE) + " render " +
                                  shellQuote(m_dir / scene) + " -o " + shellQuote(m_dir / out) + " --threads 2",
                              m_dir);
  }

  fs::path m_dir;
};

/// The huge pages a summary reports the process holding, in MiB (0 when it reports none).
long long hugePagesMiB(const std::string& summary) {
  std::smatch m;
  static const std::regex number(R"((\d+) MiB in (huge pages|them) now)");
  return std::regex_search(summary, m, number) ? std::stoll(m[1]) : 0;
}

}  // namespace

TEST_F(HugePagesCli, BigScenesRenderWithTheHeapOnHugePagesAndTheSameImage) {
  ASSERT_GT(fs::file_size(m_dir / "big.json"), ct::cli::kHugePageSceneBytes);
  const auto restarted = render("", "big.json", "restarted.exr");
  ASSERT_EQ(restarted.status, 0) << restarted.err;
  EXPECT_NE(restarted.out.find("(heap on huge pages;"), std::string::npos) << restarted.out;

  // The user's own choice stands: no restart.
  const auto chosen = render("GLIBC_TUNABLES=glibc.malloc.hugetlb=0", "big.json", "chosen.exr");
  ASSERT_EQ(chosen.status, 0) << chosen.err;
  EXPECT_EQ(chosen.out.find("heap on huge pages"), std::string::npos) << chosen.out;
  // The kernel's count says the heap got them (other libraries may hold some either way).
  EXPECT_GT(hugePagesMiB(restarted.out), hugePagesMiB(chosen.out)) << restarted.out << chosen.out;

  // A small scene is left as it is.
  const auto small = render("", "small.json", "small.exr");
  ASSERT_EQ(small.status, 0) << small.err;
  EXPECT_EQ(small.out.find("heap on huge pages"), std::string::npos) << small.out;

  // The allocator's pages change nothing drawn (the files differ in their metadata).
  const ct::Image image = ct::readImage((m_dir / "restarted.exr").string());
  ASSERT_EQ(image.width, 512);
  EXPECT_GT(*std::max_element(image.pixels.begin(), image.pixels.end()), 0.0f);  // the curve is there
  EXPECT_EQ(image.pixels, ct::readImage((m_dir / "chosen.exr").string()).pixels);
  EXPECT_EQ(image.pixels, ct::readImage((m_dir / "small.exr").string()).pixels);
}
