#pragma once
// Noise-aware comparison of two Monte Carlo renders that carry the variance of each
// pixel mean (channels "variance.R", ...). Per value, z = (a - b) / sqrt(va + vb) is
// a two-sample statistic (Welch's t when the sample counts are known). Three
// tests, each at level alpha/3 so that the whole test has false-positive rate
// <= alpha (union bound): the most extreme value (Bonferroni), the number of values
// rejected at a per-value level (exact binomial tail) and the mean z (global bias).

#include "image/diff.h"

#include <cstdint>
#include <string>
#include <vector>

namespace ct {

/// One colour channel with its variance channel in both images.
struct NoiseChannel {
  std::string name;
  int valueA = -1;
  int valueB = -1;
  int varianceA = -1;
  int varianceB = -1;
};

/// Runs the test over the included pixels (`include` empty: all); fills `zMap` with the
/// largest |z| per pixel (0 where nothing was tested, +inf for a certain difference).
NoiseStats noiseAwareTest(const Image& a, const Image& b, const std::vector<NoiseChannel>& channels,
                          const std::vector<std::uint8_t>& include, const DiffOptions& options,
                          std::vector<float>& zMap);

}  // namespace ct
