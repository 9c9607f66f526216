#pragma once
// Round cubic pieces traced as round linear chords (geometry.chord_tolerance).
//
// Embree intersects a round linear segment (a cone between two spheres) in closed
// form, several times faster than a round cubic, whose intersector iterates: on the
// peers' strand fields camera rays traced 1.5-2.8x faster through chords within 5 % of
// the radius than through the best exact pieces (docs/performance.md, "Ninth session").
// The chords only stand in for the surface Embree tests: every hit is projected back
// onto the exact cubic for its parameter, tangent and shading normal, and the chords
// of a curve form one chain whose joint spheres close the bends and the ends.
//
// The bound: linear interpolation of a C2 function over a parameter step h deviates
// from it by at most h^2 / 8 max|f''|, and a cubic Bezier's second derivative is
// 6 times a blend of its two second differences. Applied to the axis and to the
// radius, the chord tube stays within tolerance x (largest control radius) of the
// exact tube.

#include "geometry/curve_buffers.h"

#include <glm/vec4.hpp>

#include <array>

namespace ct {

/// Most chords per piece; a piece that would need more keeps its exact form.
inline constexpr int kMaxChordsPerPiece = 32;

/// Equal-parameter chords a Bezier piece (x, y, z, r) needs to stay within `tolerance`
/// times its largest control radius; 0 when it needs more than kMaxChordsPerPiece, when its
/// radius is not positive, or when tolerance <= 0.
int chordCount(const std::array<glm::dvec4, 4>& bezier, double tolerance);

/// Whether every segment of b can be traced as chords: a round curve of a cubic basis
/// with at least one segment, each within kMaxChordsPerPiece chords at `tolerance`.
bool chordable(const CurveBuffers& b, double tolerance);

/// Upper bound of the deviation of n equal-parameter chords from the piece (world units).
double chordDeviationBound(const std::array<glm::dvec4, 4>& bezier, int n);

/// The piece at parameter u (x, y, z, r).
glm::dvec4 bezierPoint(const std::array<glm::dvec4, 4>& bezier, double u);

}  // namespace ct
