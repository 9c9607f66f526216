#pragma once
// JSON scene file -> SceneDesc. Errors name the file, the JSON pointer and the
// line and column ("scene.json:12:7: /curves/3/points: a degree-3 Lagrange
// curve needs 4 points, got 3").

#include "scene/scene_desc.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace ct {

/// Film limits of the scene format (docs/scene-format.md, "Limits"), shared with the
/// command-line options that override the film.
inline constexpr int kMaxFilmSide = 16384;
/// At most this many pixels in total (8192 x 8192).
inline constexpr long long kMaxFilmPixels = 8192LL * 8192LL;
/// At most this many samples per pixel.
inline constexpr int kMaxFilmSpp = 65536;

/// Bad scene input. what() is the full formatted message; the parts are kept for tests.
class SceneError : public std::runtime_error {
 public:
  SceneError(SourceLoc loc, const std::string& message);
  const SourceLoc& loc() const { return m_loc; }
  const std::string& detail() const { return m_detail; }

 private:
  SourceLoc m_loc;
  std::string m_detail;
};

/// `--set /json/pointer=value`: value is parsed as JSON, or taken as a string if it is not JSON.
struct SceneOverride {
  std::string pointer;
  std::string value;
};

/// Splits a `--set` argument "/json/pointer=value" at its first '='; SceneError if there is none.
SceneOverride parseSceneOverride(const std::string& argument);

/// Reads and validates a scene file (a file holding only a `curves` array is a valid scene).
SceneDesc loadScene(const std::string& path, const std::vector<SceneOverride>& overrides = {});

/// The same from text already in memory; `path` is used for messages and to resolve relative files.
SceneDesc parseScene(std::string text, const std::string& path, const std::vector<SceneOverride>& overrides = {});

}  // namespace ct
