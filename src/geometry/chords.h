#pragma once
// Round cubic pieces traced as round linear chords (geometry.chord_tolerance).
//
// Embree intersects a round linear segment (a cone between two spheres) in closed
// form, a round cubic iteratively: on the peers' strand fields camera rays traced
// 1.6-1.7x faster through chords within 2-20 % of the radius than through the best exact
// pieces, and renders took 15-40 % less time (docs/performance.md, "Ninth session").
// The chords only stand in for the surface Embree tests: every hit is projected back
// onto the exact cubic for its parameter, tangent and shading normal, and the chords
// of a curve form one chain whose joint spheres close the bends and the ends.
//
// The bound: linear interpolation of a C2 function over a parameter step h deviates
// from it by at most h^2 / 8 max|f''|, and a cubic Bezier's second derivative is
// 6 times a blend of its two second differences. Applied to the axis and to the
// radius, the chord tube stays within the allowed deviation of the exact tube: the
// smaller of a fraction of the piece's largest radius (for every ray) and a fraction
// of a pixel at the piece's distance from the camera (so close-ups stay smooth).

#include "geometry/curve_buffers.h"
#include "scene/scene_desc.h"

#include <glm/vec4.hpp>

#include <array>
#include <cstddef>

namespace ct {

/// Most chords per piece; a curve with a piece that would need more stays exact.
inline constexpr int kMaxChordsPerPiece = 32;

/// How far chords may stray from the exact tube.
struct ChordRule {
  double tolerance = 0.0;       ///< fraction of the piece's largest radius; <= 0: no chords
  double pixelTolerance = 0.0;  ///< fraction of a pixel at the piece (camera, imageHeight); <= 0: not used
  CameraDesc camera;
  int imageHeight = 512;
};

/// The deviation a piece's chords may have (world units; 0: none).
double allowedChordDeviation(const std::array<glm::dvec4, 4>& bezier, const ChordRule& rule);

/// Equal-parameter chords a Bezier piece (x, y, z, r) needs to stay within `allowed`
/// (world units); 0 when it needs more than kMaxChordsPerPiece or allowed is not positive.
int chordCount(const std::array<glm::dvec4, 4>& bezier, double allowed);

/// The chords of the whole curve b under `rule`, or 0 when it cannot be traced as chords:
/// not round, of the linear basis, without segments, or with a piece needing too many.
std::size_t curveChordCount(const CurveBuffers& b, const ChordRule& rule);

/// Upper bound of the deviation of n equal-parameter chords from the piece (world units).
double chordDeviationBound(const std::array<glm::dvec4, 4>& bezier, int n);

/// The largest radius of a Bezier piece's control points (x, y, z, r).
double largestControlRadius(const std::array<glm::dvec4, 4>& bezier);

}  // namespace ct
