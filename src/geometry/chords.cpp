#include "geometry/chords.h"

#include "geometry/flat_tessellation.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace ct {

namespace {

/// max |f''| over [0, 1] of the axis plus that of the radius.
double tubeSecondDerivativeBound(const std::array<glm::dvec4, 4>& bz) {
  const double radius =
      6.0 * std::max(std::abs(bz[0].w - 2.0 * bz[1].w + bz[2].w), std::abs(bz[1].w - 2.0 * bz[2].w + bz[3].w));
  return secondDerivativeBound(bz) + radius;
}

}  // namespace

double largestControlRadius(const std::array<glm::dvec4, 4>& bz) {
  return std::max(std::max(bz[0].w, bz[1].w), std::max(bz[2].w, bz[3].w));
}

double allowedChordDeviation(const std::array<glm::dvec4, 4>& bz, const ChordRule& rule) {
  if (!(rule.tolerance > 0.0)) return 0.0;
  double allowed = rule.tolerance * largestControlRadius(bz);
  if (rule.pixelTolerance > 0.0) {
    allowed = std::min(allowed, rule.pixelTolerance * pixelSizeAt(bz, rule.camera, rule.imageHeight));
  }
  return std::isfinite(allowed) ? std::max(allowed, 0.0) : 0.0;
}

double chordDeviationBound(const std::array<glm::dvec4, 4>& bezier, int n) {
  const double h = 1.0 / std::max(1, n);
  return h * h / 8.0 * tubeSecondDerivativeBound(bezier);
}

int chordCount(const std::array<glm::dvec4, 4>& bezier, double allowed) {
  if (!(allowed > 0.0) || !std::isfinite(allowed)) return 0;
  const double need = std::sqrt(tubeSecondDerivativeBound(bezier) / (8.0 * allowed));
  if (!std::isfinite(need) || need > kMaxChordsPerPiece) return 0;
  return std::max(1, static_cast<int>(std::ceil(need)));
}

std::size_t curveChordCount(const CurveBuffers& b, const ChordRule& rule) {
  if (!(rule.tolerance > 0.0) || b.style != CurveStyle::Round || b.basis == CurveBasis::Linear ||
      b.segmentCount() == 0) {
    return 0;
  }
  std::size_t total = 0;
  for (std::size_t s = 0; s < b.segmentCount(); ++s) {
    const std::array<glm::dvec4, 4> bz = segmentBezier(b, s);
    const int n = chordCount(bz, allowedChordDeviation(bz, rule));
    if (n == 0) return 0;
    total += static_cast<std::size_t>(n);
  }
  return total;
}

}  // namespace ct
