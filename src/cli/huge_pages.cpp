#include "cli/huge_pages.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <unistd.h>

namespace ct::cli {

namespace {

char** g_argv = nullptr;

#if CT_HUGE_PAGE_RESTART
/// Whether the kernel backs a heap that asks for huge pages with them, and only then
/// ("always" gives them without asking; "never" refuses).
bool hugePagesOnRequest() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  return std::getline(in, line) && line.find("[madvise]") != std::string::npos;
}
#endif

}  // namespace

void setCommandLine(int, char** argv) { g_argv = argv; }

void restartWithHugePages(std::uintmax_t inputBytes) {
#if CT_HUGE_PAGE_RESTART
  if (inputBytes < kHugePageSceneBytes || g_argv == nullptr) return;
  const char* before = std::getenv("GLIBC_TUNABLES");
  const std::string tunables = before ? before : "";
  // The user's own choice stands, and the restarted process sees it too (no second restart).
  if (tunables.find("glibc.malloc.hugetlb") != std::string::npos || !hugePagesOnRequest()) return;
  const std::string setting = "glibc.malloc.hugetlb=1";
  if (::setenv("GLIBC_TUNABLES", (tunables.empty() ? setting : tunables + ":" + setting).c_str(), 1) != 0) return;
  std::fflush(nullptr);
  ::execv("/proc/self/exe", g_argv);
  // No restart (no /proc, say): go on with the heap as it is.
  if (before)
    ::setenv("GLIBC_TUNABLES", tunables.c_str(), 1);
  else
    ::unsetenv("GLIBC_TUNABLES");
#else
  (void)inputBytes;
#endif
}

std::string hugePageNote() {
  long long mib = 0;
  std::ifstream in("/proc/self/smaps_rollup");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("AnonHugePages:", 0) != 0) continue;
    std::istringstream fields(line.substr(14));
    long long kib = 0;
    if (fields >> kib) mib = kib / 1024;
    break;
  }
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  const std::string t = tunables ? tunables : "";
  const bool heap = t.find("glibc.malloc.hugetlb=1") != std::string::npos ||
                    t.find("glibc.malloc.hugetlb=2") != std::string::npos;
  if (heap) return "(heap on huge pages; " + std::to_string(mib) + " MiB in them now)";
  return mib > 0 ? "(" + std::to_string(mib) + " MiB in huge pages now)" : "";
}

}  // namespace ct::cli
