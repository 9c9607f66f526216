#include "render/interrupt.h"

#include <csignal>
#include <cstring>
#include <unistd.h>

namespace ct {

namespace {

std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void onSignal(int) {
  if (g_interrupted.exchange(true)) _exit(130);  // second signal: quit now
  // Only async-signal-safe calls here: write(2), no stdio.
  const char msg[] =
      "\ncurvetrace: interrupted; finishing the tiles in progress and writing the partial image "
      "(interrupt again to quit at once)\n";
  const ssize_t ignored = write(STDERR_FILENO, msg, sizeof msg - 1);
  (void)ignored;
}

}  // namespace

void installInterruptHandlers() {
  g_interrupted = false;
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

void removeInterruptHandlers() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

std::atomic<bool>& interruptFlag() { return g_interrupted; }

}  // namespace ct
