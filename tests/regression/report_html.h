#pragma once
// The self-contained HTML page of the regression report: one row per case with the
// reference, the new image and the diff heat map (base64 PNG data: URIs), a flicker
// toggle, a reference/new wipe slider and the statistics. No network resources.
// Opened with "#selftest" it checks itself (images decoded, toggles and sliders change
// what is shown) and writes "PASS ..." or "FAIL ..." into <pre id="selftest">.

#include <string>
#include <utility>
#include <vector>

namespace ct::regression {

/// One case as shown in the report.
struct ReportCase {
  std::string name;
  std::string verdict;   ///< PASS, WARNING, FAILURE, MISMATCH, FILE ERROR, NOT RUN, ...
  std::string message;   ///< why there is no comparison (render failed, no reference)
  std::string refUri;    ///< data:image/png;base64,... or "" when missing
  std::string newUri;
  std::string diffUri;
  int width = 0;         ///< pixels of the images (for the 3x display size)
  int height = 0;
  std::vector<std::pair<std::string, std::string>> stats;  ///< label, value
};

/// The whole page. `title` heads it, `notes` is a line under the title.
std::string reportHtml(const std::string& title, const std::string& notes, const std::vector<ReportCase>& cases);

/// Escapes &, <, >, " and ' for HTML text and attributes.
std::string htmlEscape(const std::string& text);

/// RFC 4648 base64 of bytes.
std::string base64(const std::string& bytes);

}  // namespace ct::regression
