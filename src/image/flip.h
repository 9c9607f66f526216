#pragma once
// FLIP, the perceptual difference evaluator of Andersson et al., "FLIP: A Difference
// Evaluator for Alternating Images" (HPG 2020), and its HDR extension ("Visualizing
// Errors in Rendered High Dynamic Range Images", Eurographics 2021). Written from the
// papers' formulas; docs/diff.md lists the constants.

#include <cstdint>
#include <vector>

namespace ct {

/// Default observer: a 0.7 m wide 4K monitor seen from 0.7 m (67 pixels per degree).
inline constexpr double kDefaultPixelsPerDegree = 67.0;

/// LDR-FLIP of two sRGB-encoded RGB images (interleaved, width*height*3, values
/// clamped to [0,1]). Returns the per-pixel error in [0,1].
std::vector<float> ldrFlip(const std::vector<float>& referenceSrgb,
                           const std::vector<float>& testSrgb, int width, int height,
                           double pixelsPerDegree = kDefaultPixelsPerDegree);

/// The most exposures HDR-FLIP evaluates: a bracket of more stops is spread over this
/// many (no rendered image spans 32 stops from its median to its brightest pixel).
inline constexpr int kMaxHdrFlipExposures = 32;

/// HDR-FLIP result: the per-pixel maximum of LDR-FLIP over an exposure bracket.
struct HdrFlipResult {
  std::vector<float> map;
  double startExposure = 0.0;  ///< stops
  double stopExposure = 0.0;   ///< stops
  int exposures = 0;
};

/// HDR-FLIP of two linear (scene-referred) RGB images, interleaved width*height*3. The
/// exposure range comes from the reference as in the HDR-FLIP paper (ACES tone mapper).
HdrFlipResult hdrFlip(const std::vector<float>& referenceLinear,
                      const std::vector<float>& testLinear, int width, int height,
                      double pixelsPerDegree = kDefaultPixelsPerDegree);

/// Pooled FLIP values over the pixels where `include` is nonzero (all when empty).
struct FlipPool {
  double mean = 0.0;
  double weightedMedian = 0.0;  ///< value below which half of the total error mass lies
  double max = 0.0;
  int maxIndex = 0;  ///< pixel index of the maximum
};

/// Mean, weighted median and maximum of a FLIP map.
FlipPool poolFlip(const std::vector<float>& map, const std::vector<std::uint8_t>& include);

}  // namespace ct
