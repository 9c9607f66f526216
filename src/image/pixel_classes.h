#pragma once
// Pixel classes from a coverage (alpha) or ID channel: background (no curve in either
// image), curve interior (fully covered in both, neighbours covered alike) and curve
// edge (everything else that is covered), plus the coverage-change counts.

#include "image/image_io.h"

#include <cstdint>
#include <vector>

namespace ct {

/// Class codes stored per pixel.
enum class PixelClass : std::uint8_t { Background = 0, Edge = 1, Interior = 2, Excluded = 255 };

/// Where coverage comes from in each image.
struct CoverageSource {
  int channelA = -1;
  int channelB = -1;
  bool isId = false;  ///< ID channel: hit = value != backgroundId, always full coverage
  float backgroundId = -1.0f;
};

/// Per-pixel classes and coverage changes over the included pixels.
struct PixelClassification {
  std::vector<std::uint8_t> classes;  ///< PixelClass per pixel
  std::int64_t hitToMiss = 0;         ///< covered in A, not in B
  std::int64_t missToHit = 0;         ///< not covered in A, covered in B
};

/// Classifies every pixel; `include` (empty: all) marks the compared pixels.
PixelClassification classifyPixels(const Image& a, const Image& b, const CoverageSource& source,
                                   const std::vector<std::uint8_t>& include);

}  // namespace ct
