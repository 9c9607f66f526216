// Noise-aware two-sample test; see noise_aware.h.
#include "image/noise_aware.h"

#include "image/stat_math.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace ct {

namespace {

/// True when v is exactly representable as an IEEE half (as every value of a half EXR is).
bool isHalfExact(float v) {
  if (v == 0.0f || !std::isfinite(v)) return true;
  const float a = std::abs(v);
  if (a > 65504.0f) return false;
  if (a < 0x1p-14f) {
    const float steps = a * 0x1p24f;  // subnormal halves are multiples of 2^-24
    return steps == std::floor(steps);
  }
  std::uint32_t bits;
  std::memcpy(&bits, &a, sizeof bits);
  return (bits & 0x1FFFu) == 0;  // half keeps 10 of float's 23 mantissa bits
}

/// Half-float spacing at v (2^-24 below the normal range).
double halfUlp(double v) {
  const double a = std::abs(v);
  if (a < 0x1p-14) return 0x1p-24;
  return std::exp2(std::floor(std::log2(a)) - 10.0);
}

/// Whether every tested value and variance of an image is half-exact.
bool storedAsHalf(const Image& img, const std::vector<NoiseChannel>& channels, bool isA) {
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      for (const NoiseChannel& c : channels)
        if (!isHalfExact(img.at(x, y, isA ? c.valueA : c.valueB)) ||
            !isHalfExact(img.at(x, y, isA ? c.varianceA : c.varianceB)))
          return false;
  return true;
}

}  // namespace

NoiseStats noiseAwareTest(const Image& a, const Image& b, const std::vector<NoiseChannel>& channels,
                          const std::vector<std::uint8_t>& include, const DiffOptions& options,
                          std::vector<float>& zMap) {
  NoiseStats s;
  s.active = !channels.empty();
  s.alpha = options.noiseAlpha;
  s.perTestAlpha = options.noisePerTestAlpha;
  for (const NoiseChannel& c : channels) s.channels.push_back(c.name);
  const std::size_t npix = static_cast<std::size_t>(a.width) * a.height;
  zMap.assign(npix, 0.0f);
  if (!s.active) return s;

  const double nA = options.noiseSamplesA, nB = options.noiseSamplesB;
  // Half-float storage rounds each value by up to half an ulp and flushes small variances
  // to 0: add (ulp/2)^2 for the value and half a step for the variance (a bound, so the
  // test stays conservative), otherwise one-ulp differences on noise-free sky would be
  // "certain" differences.
  const bool halfA = storedAsHalf(a, channels, true), halfB = storedAsHalf(b, channels, false);
  s.halfQuantization = halfA || halfB;
  const bool welch = nA > 1.0 && nB > 1.0;
  double minP = 1.0;
  double zSum = 0.0;
  double zVarianceSum = 0.0;  // Var(z) under the null: 1, or dof/(dof-2) for Student t
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * a.width + x;
      if (!include.empty() && !include[i]) continue;
      for (const NoiseChannel& c : channels) {
        const double va = a.at(x, y, c.varianceA), vb = b.at(x, y, c.varianceB);
        const double xa = a.at(x, y, c.valueA), xb = b.at(x, y, c.valueB);
        if (!std::isfinite(va) || !std::isfinite(vb) || !std::isfinite(xa) || !std::isfinite(xb))
          continue;
        const double d = xa - xb;
        double qa = 0.0, qb = 0.0;
        if (halfA) qa = 0.25 * halfUlp(xa) * halfUlp(xa) + 0.5 * halfUlp(va);
        if (halfB) qb = 0.25 * halfUlp(xb) * halfUlp(xb) + 0.5 * halfUlp(vb);
        const double v = std::max(0.0, va) + std::max(0.0, vb) + qa + qb;
        double z;
        double p;
        double dof = std::numeric_limits<double>::infinity();
        if (v <= 0.0) {
          // No noise on either side (e.g. background): any difference is certain.
          if (d == 0.0) continue;
          z = std::copysign(std::numeric_limits<double>::infinity(), d);
          p = 0.0;
          ++s.certainRejections;
        } else {
          z = d / std::sqrt(v);
          if (welch) {
            // Welch-Satterthwaite degrees of freedom of the two variance estimates.
            const double den = va * va / (nA - 1.0) + vb * vb / (nB - 1.0);
            dof = den > 0.0 ? v * v / den : std::numeric_limits<double>::infinity();
          }
          p = welch ? studentTwoSidedP(z, dof) : normalTwoSidedP(z);
          zSum += z;
          zVarianceSum += (std::isfinite(dof) && dof > 2.0) ? dof / (dof - 2.0) : 1.0;
        }
        ++s.tests;
        if (p < s.perTestAlpha) ++s.rejections;
        if (p < minP || (p == minP && std::abs(z) > s.maxAbsZ)) {
          minP = p;
          s.maxAbsZ = std::abs(z);
          s.maxX = x;
          s.maxY = y;
          s.maxChannel = c.name;
        }
        zMap[i] = std::max(zMap[i], static_cast<float>(std::abs(z)));
      }
    }
  }
  if (s.tests == 0) return s;
  s.extremePValue = std::min(1.0, minP * static_cast<double>(s.tests));
  s.binomialPValue = binomialUpperTail(s.tests, s.rejections, s.perTestAlpha);
  const std::int64_t finiteTests = s.tests - s.certainRejections;
  if (finiteTests > 0 && zVarianceSum > 0.0) {
    s.meanZ = zSum / static_cast<double>(finiteTests);
    // The sum of independent z has variance sum(Var z_i).
    s.meanZPValue = normalTwoSidedP(zSum / std::sqrt(zVarianceSum));
  }
  s.combinedPValue =
      std::min(1.0, 3.0 * std::min({s.extremePValue, s.binomialPValue, s.meanZPValue}));
  s.rejected = s.combinedPValue < s.alpha;
  return s;
}

}  // namespace ct
