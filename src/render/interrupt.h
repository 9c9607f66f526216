#pragma once
// Ctrl-C handling for long renders: the first SIGINT/SIGTERM sets a flag the
// renderer polls between pixel rows (it then writes what it has); a second one
// ends the process at once with status 130.

#include <atomic>

namespace ct {

/// Installs the SIGINT/SIGTERM handlers and clears the flag.
void installInterruptHandlers();
/// Restores the default handlers.
void removeInterruptHandlers();
/// The flag set by the first signal (lock-free, safe to poll from any thread).
std::atomic<bool>& interruptFlag();

}  // namespace ct
