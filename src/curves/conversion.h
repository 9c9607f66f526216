#pragma once
// Lowering any curve to cubic Bezier segments (what the renderer draws) or polylines.

#include "curves/curve.h"

#include <array>

namespace ct {

struct CubicSegment {
  double t0 = 0.0;  ///< global parameter range the segment covers
  double t1 = 1.0;
  std::array<Vec3, 4> p;
};

struct CubicConversion {
  std::vector<CubicSegment> segments;
  double maxError = 0.0;  ///< measured maximum distance to the true curve
  bool exact = false;     ///< true when every piece had degree <= 3
};

/// Exact for pieces of degree <= 3 (degree elevation); degree > 3 pieces by Hermite
/// cubics halved until the measured deviation is <= tolerance; curves without Bezier
/// pieces (circle, helix, drag) by a clamped C2 cubic spline whose knots are refined
/// until the measured deviation is <= tolerance. The deviation is the maximum distance
/// at matched parameters over 33 samples per segment (an upper bound of the distance
/// to the nearest curve point). tolerance <= 0 means 1e-4 of the bounding-box diagonal;
/// CurveError("tolerance") if it is NaN or infinite. Refinement stops at the rounding
/// floor (64 ulps of the largest coordinate) and is capped (depth 30, 2^20 segments);
/// maxError is what was achieved, even if above tolerance.
CubicConversion toCubicBeziers(const Curve& c, double tolerance = 0.0);

struct Polyline {
  std::vector<Vec3> points;
  std::vector<double> params;
};

/// Adaptive polyline whose chords deviate from the curve by at most chordTolerance
/// (checked at probe points, bisection depth at most 30); <= 0 means 1e-4 of the
/// bounding-box diagonal. Points start and end at the domain's ends.
Polyline toPolyline(const Curve& c, double chordTolerance);

}  // namespace ct
