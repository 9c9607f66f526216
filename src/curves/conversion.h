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

/// Exact for pieces of degree <= 3 (degree elevation); otherwise adaptive
/// subdivision until the measured deviation is <= tolerance. tolerance <= 0
/// means 1e-4 of the bounding-box diagonal.
CubicConversion toCubicBeziers(const Curve& c, double tolerance = 0.0);

struct Polyline {
  std::vector<Vec3> points;
  std::vector<double> params;
};

/// Adaptive polyline whose chords deviate from the curve by at most chordTolerance.
Polyline toPolyline(const Curve& c, double chordTolerance);

}  // namespace ct
