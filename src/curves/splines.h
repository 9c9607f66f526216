#pragma once
// Interpolating splines through p_0..p_n with pieces meeting at the points,
// piece i over [t_i, t_{i+1}] (lecture: "(Natural) Splines"). All solves are
// O(n) banded (tridiagonal / cyclic tridiagonal), see banded_solve.h.

#include "curves/curve.h"

namespace ct {

/// C0 piecewise-linear interpolation. params strictly increasing, one per point.
std::unique_ptr<Curve> makeLinearSpline(std::vector<Vec3> points, std::vector<double> params);

/// C1 piecewise quadratic. n pieces have 3n coefficients; interpolation gives 2n
/// conditions and C1 at the n-1 inner joints n-1 more, so exactly one condition
/// is left: we fix the start derivative (default zero, as in the lecture).
/// Fixing both ends would over-determine the system.
std::unique_ptr<Curve> makeQuadraticSpline(std::vector<Vec3> points, std::vector<double> params,
                                           const Vec3& startDerivative = Vec3(0.0));

enum class SplineBoundary { Natural, Clamped, NotAKnot, Periodic };

struct CubicBoundary {
  SplineBoundary type = SplineBoundary::Natural;
  Vec3 startDerivative{0.0};  ///< for Clamped
  Vec3 endDerivative{0.0};    ///< for Clamped
};

/// C2 piecewise cubic. Periodic closes the curve: if the last point does not
/// equal the first, params must have one more entry than points (the parameter
/// at which the curve returns to p_0); the result is C2 at p_0 too.
/// Not-a-knot needs at least 4 points (falls back as documented otherwise).
std::unique_ptr<Curve> makeCubicSpline(std::vector<Vec3> points, std::vector<double> params,
                                       const CubicBoundary& boundary = {});

}  // namespace ct
