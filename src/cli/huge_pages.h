#pragma once
// The heap of a big render on transparent huge pages.
//
// Loading and building a scene of 10^6 strands touches about 1.4 GB of fresh heap, 4 KiB at a
// time: 350 000 page faults, a sixth of the run on this kind of virtual machine. glibc can ask
// the kernel for 2 MiB pages for its heap (the tunable glibc.malloc.hugetlb=1, glibc 2.35 and
// later), which cuts the faults fivefold and the whole render by 10-20 % (docs/performance.md,
// "Thirteenth session"). Tunables are read only when a process starts, so `render` starts
// itself again with it, before any other work, when the scene file is big; small scenes lose
// time to 2 MiB pages they barely use and are left as they are.

#include "cli/sanitized.h"

#include <cstdint>
#include <string>

#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 35)) && !CT_SANITIZED
#define CT_HUGE_PAGE_RESTART 1
#else
#define CT_HUGE_PAGE_RESTART 0
#endif

namespace ct::cli {

/// Scene files from this size on (about 75 000 single-segment strands) are rendered with
/// the heap on huge pages.
inline constexpr std::uintmax_t kHugePageSceneBytes = std::uintmax_t{16} << 20;

/// Remembers the command line, for restartWithHugePages(). Called first thing by main().
void setCommandLine(int argc, char** argv);

/// Starts this process again (execv of /proc/self/exe with the same arguments) with
/// glibc.malloc.hugetlb=1 added to GLIBC_TUNABLES, when `inputBytes` >= kHugePageSceneBytes,
/// glibc is new enough, the kernel gives huge pages on request (transparent_hugepage
/// "madvise"), no sanitizer owns the heap, and GLIBC_TUNABLES does not already choose (which is
/// how to opt out: GLIBC_TUNABLES=glibc.malloc.hugetlb=0). Returns when it does not restart,
/// or when the restart fails. Call it before any thread is started or output written.
void restartWithHugePages(std::uintmax_t inputBytes);

/// For the summary: "(N MiB in huge pages now)", from /proc/self/smaps_rollup, and whether
/// the heap asks for them (GLIBC_TUNABLES, set by the restart or by the user): "(heap on
/// huge pages; N MiB in them now)". Empty when there are none and the heap does not ask.
std::string hugePageNote();

}  // namespace ct::cli
