#include "geometry/chords.h"

#include "geometry/flat_tessellation.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace ct {

namespace {

/// max |f''| over [0, 1] of the axis plus that of the radius.
double secondDerivativeBound(const std::array<glm::dvec4, 4>& bz) {
  const glm::dvec4 a = bz[0] - 2.0 * bz[1] + bz[2];
  const glm::dvec4 b = bz[1] - 2.0 * bz[2] + bz[3];
  const double axis = std::max(glm::length(glm::dvec3(a)), glm::length(glm::dvec3(b)));
  const double radius = std::max(std::abs(a.w), std::abs(b.w));
  return 6.0 * (axis + radius);
}

}  // namespace

double allowedChordDeviation(const std::array<glm::dvec4, 4>& bz, const ChordRule& rule) {
  if (!(rule.tolerance > 0.0)) return 0.0;
  const double rmax = std::max(std::max(bz[0].w, bz[1].w), std::max(bz[2].w, bz[3].w));
  double allowed = rule.tolerance * rmax;
  if (rule.pixelTolerance > 0.0) {
    allowed = std::min(allowed, rule.pixelTolerance * pixelSizeAt(bz, rule.camera, rule.imageHeight));
  }
  return std::isfinite(allowed) ? std::max(allowed, 0.0) : 0.0;
}

double chordDeviationBound(const std::array<glm::dvec4, 4>& bezier, int n) {
  const double h = 1.0 / std::max(1, n);
  return h * h / 8.0 * secondDerivativeBound(bezier);
}

int chordCount(const std::array<glm::dvec4, 4>& bezier, double allowed) {
  if (!(allowed > 0.0) || !std::isfinite(allowed)) return 0;
  const double need = std::sqrt(secondDerivativeBound(bezier) / (8.0 * allowed));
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

glm::dvec4 bezierPoint(const std::array<glm::dvec4, 4>& bz, double u) {
  const double v = 1.0 - u;
  return v * v * v * bz[0] + 3.0 * v * v * u * bz[1] + 3.0 * v * u * u * bz[2] + u * u * u * bz[3];
}

}  // namespace ct
