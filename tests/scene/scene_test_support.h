#pragma once
// Helpers shared by the scene tests.

#include "scene/scene_parser.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

namespace ct::test {

/// The SceneError that parsing `text` throws (a test failure if none).
inline SceneError parseError(const std::string& text,
                             const std::vector<SceneOverride>& overrides = {},
                             const std::string& file = "scene.json") {
  try {
    parseScene(text, file, overrides);
  } catch (const SceneError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a SceneError for:\n" << text;
  return SceneError(SourceLoc{}, "no error");
}

/// 1-based line and column (in bytes; tests use ASCII) of the `occurrence`-th
/// match of needle, computed by counting newlines: independent of the parser.
inline std::pair<int, int> lineColOf(const std::string& text, const std::string& needle,
                                     int occurrence = 0) {
  std::size_t pos = text.find(needle);
  for (int i = 0; i < occurrence && pos != std::string::npos; ++i) pos = text.find(needle, pos + 1);
  if (pos == std::string::npos) {
    ADD_FAILURE() << "needle not found: " << needle;
    return {0, 0};
  }
  int line = 1;
  std::size_t lineStart = 0;
  for (std::size_t i = 0; i < pos; ++i) {
    if (text[i] == '\n') {
      ++line;
      lineStart = i + 1;
    }
  }
  return {line, static_cast<int>(pos - lineStart) + 1};
}

/// "file:line:col: " for the match of needle.
inline std::string where(const std::string& text, const std::string& needle, int occurrence = 0,
                         const std::string& file = "scene.json") {
  const auto [line, col] = lineColOf(text, needle, occurrence);
  return file + ":" + std::to_string(line) + ":" + std::to_string(col) + ": ";
}

}  // namespace ct::test
