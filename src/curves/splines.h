#pragma once
// Interpolating splines through p_0..p_n with pieces meeting at the points,
// piece i over [t_i, t_{i+1}] (lecture: "(Natural) Splines"). All solves are
// O(n) banded (tridiagonal / cyclic tridiagonal), see banded_solve.h.

#include "curves/curve.h"

namespace ct {

// Common to all three constructions: kind "linear_spline" / "quadratic_spline" /
// "cubic_spline"; piece i is a Bezier piece over [t_i, t_{i+1}]; controlPoints()
// are the given points and controlParams() their t_i. Errors are CurveError with
// input "points" (too few), "points/i" (not finite), "params" (count),
// "params/j" (not strictly increasing, see requireIncreasing),
// "start_derivative" / "end_derivative" (not finite) and "boundary".

/// C0 piecewise-linear interpolation (degree-1 pieces, native form Linear).
/// At least 2 points; params strictly increasing, one per point.
std::unique_ptr<Curve> makeLinearSpline(std::vector<Vec3> points, std::vector<double> params);

/// C1 piecewise quadratic. n pieces have 3n coefficients; interpolation gives 2n
/// conditions and C1 at the n-1 inner joints n-1 more, so exactly one condition
/// is left: we fix the start derivative (default zero, as in the lecture).
/// Fixing both ends would over-determine the system. Pieces are quadratic
/// Bezier pieces; m_{i+1} = 2 (p_{i+1} - p_i) / h_i - m_i (a bidiagonal solve).
std::unique_ptr<Curve> makeQuadraticSpline(std::vector<Vec3> points, std::vector<double> params,
                                           const Vec3& startDerivative = Vec3(0.0));

enum class SplineBoundary { Natural, Clamped, NotAKnot, Periodic };

struct CubicBoundary {
  SplineBoundary type = SplineBoundary::Natural;
  Vec3 startDerivative{0.0};  ///< for Clamped
  Vec3 endDerivative{0.0};    ///< for Clamped
};

/// C2 piecewise cubic (at least 2 points), solved for the derivatives at the
/// points with one O(n) tridiagonal (periodic: cyclic) system.
/// - Natural: p'' = 0 at both ends. Clamped: p'(t_0), p'(t_n) as given.
/// - Not-a-knot: p''' continuous at t_1 and t_{n-1}. With 3 points that makes
///   both pieces one parabola (the interpolating one), with 2 points the chord.
/// - Periodic closes the curve and is C2 at p_0 too. Closing convention: if the
///   last point equals the first exactly, it is the closure and params has one
///   entry per point; otherwise the closing piece p_n -> p_0 is added and params
///   must have one more entry than points (the parameter at which the curve
///   returns to p_0, = domain().hi). A caller deriving params from a
///   Parameterization parameterises the points with p_0 appended. controlPoints()
///   are the points as given, controlParams() their own t_i (without the extra one).
///   Needs at least 2 distinct points ("boundary" error otherwise).
std::unique_ptr<Curve> makeCubicSpline(std::vector<Vec3> points, std::vector<double> params,
                                       const CubicBoundary& boundary = {});

}  // namespace ct
