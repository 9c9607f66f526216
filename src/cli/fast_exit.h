#pragma once
// Leaving a finished render at once. Once its images are written and its summary printed,
// `render` has nothing left to do but tear down: the scene description, the BVH, the film,
// TBB's threads, and the finalisers of the 260 libraries the image module pulled in. From the
// last write to the end of the process took 22-25 ms at 10^3 and 10^4 strands, 36 ms at 10^5
// and 70 ms at 10^6; leaving at once saves 7-10 ms of it at 10^3 and 10^4 and about 40 ms at
// 10^5 (the kernel's part stays; docs/performance.md, "Thirteenth session"). The operating
// system frees all of it anyway.

#include "cli/sanitized.h"

namespace ct::cli {

/// Flushes stdout and stderr (C and C++ streams) and ends the process with `status`, without
/// destructors, atexit handlers or library finalisers; returns `status` instead in a sanitizer
/// build, whose leak check needs the normal exit. Call it only when every file the command
/// writes is complete and closed.
int exitWhenDone(int status);

}  // namespace ct::cli
