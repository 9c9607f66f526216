#pragma once
// Render progress on stderr: on a terminal one line rewritten with \r
// (percent, ETA, Mrays/s); otherwise a plain line at every 10%; nothing when quiet.

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <mutex>

namespace ct {

class ProgressReporter {
 public:
  /// total = number of work units (tiles). out defaults to stderr.
  ProgressReporter(int total, bool quiet, std::FILE* out = stderr);
  /// Thread-safe: one unit finished after tracing `rays` rays.
  void unitDone(std::uint64_t rays);
  /// Ends the progress line (call once, after the last unit or on interruption).
  void finish();

 private:
  void print(bool final);

  int m_total;
  bool m_quiet;
  std::FILE* m_out;
  bool m_tty;
  std::mutex m_mutex;
  int m_done = 0;
  std::uint64_t m_rays = 0;
  int m_lastDecile = 0;
  std::chrono::steady_clock::time_point m_start, m_lastPrint;
  bool m_printed = false;
};

}  // namespace ct
