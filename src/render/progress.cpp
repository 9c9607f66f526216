#include "render/progress.h"

#include <unistd.h>

namespace ct {

ProgressReporter::ProgressReporter(int total, bool quiet, std::FILE* out)
    : m_total(total > 0 ? total : 1), m_quiet(quiet), m_out(out), m_tty(isatty(fileno(out)) != 0),
      m_start(std::chrono::steady_clock::now()), m_lastPrint(m_start) {}

void ProgressReporter::unitDone(std::uint64_t rays) {
  if (m_quiet) return;
  std::lock_guard<std::mutex> lock(m_mutex);
  ++m_done;
  m_rays += rays;
  const auto now = std::chrono::steady_clock::now();
  if (m_tty) {
    if (now - m_lastPrint >= std::chrono::milliseconds(200) || m_done == m_total) {
      m_lastPrint = now;
      print(false);
    }
  } else {
    const int decile = m_done * 10 / m_total;
    if (decile > m_lastDecile) {
      m_lastDecile = decile;
      print(false);
    }
  }
}

void ProgressReporter::print(bool final) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
  const double fraction = static_cast<double>(m_done) / m_total;
  const double mrays = elapsed > 0.0 ? static_cast<double>(m_rays) / elapsed * 1e-6 : 0.0;
  const double eta = fraction > 0.0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  if (m_tty) {
    std::fprintf(m_out, "\rrendering %5.1f%%  elapsed %6.1f s  ETA %6.1f s  %7.2f Mrays/s ", 100.0 * fraction,
                 elapsed, final ? 0.0 : eta, mrays);
  } else {
    std::fprintf(m_out, "rendering: %3.0f%% after %.1f s (%.2f Mrays/s)\n", 100.0 * fraction, elapsed, mrays);
  }
  std::fflush(m_out);
  m_printed = true;
}

void ProgressReporter::finish() {
  if (m_quiet) return;
  std::lock_guard<std::mutex> lock(m_mutex);
  if (m_tty && m_printed) {
    print(true);
    std::fputc('\n', m_out);
    std::fflush(m_out);
  }
}

}  // namespace ct
