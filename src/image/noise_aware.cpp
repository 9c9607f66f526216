// Noise-aware two-sample test; see noise_aware.h.
#include "image/noise_aware.h"

#include "image/stat_math.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ct {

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
        if (!std::isfinite(va) || !std::isfinite(vb) || !std::isfinite(xa) || !std::isfinite(xb)) continue;
        const double d = xa - xb;
        const double v = std::max(0.0, va) + std::max(0.0, vb);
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
  s.combinedPValue = std::min(1.0, 3.0 * std::min({s.extremePValue, s.binomialPValue, s.meanZPValue}));
  s.rejected = s.combinedPValue < s.alpha;
  return s;
}

}  // namespace ct
