#pragma once
// Differential-geometric quantities of any Curve.

#include "curves/curve.h"

namespace ct {

/// |p' x p''| / |p'|^3; 0 where the speed vanishes.
double curvature(const Curve& c, double t);

/// Arc length over [a, b] by adaptive Gauss-Legendre quadrature, split at the joints;
/// relative error below relTol on smooth curves.
double arcLength(const Curve& c, double a, double b, double relTol = 1e-12);
double arcLength(const Curve& c);

/// A bounding box of the curve: exact per-axis extrema for Bezier pieces of degree <= 3,
/// twice-subdivided hulls for higher degrees, otherwise dense sampling widened by a
/// bound on the chord deviation.
Aabb curveBounds(const Curve& c);

/// Continuity at one joint: the highest k <= 3 for which the curve is C^k and G^k there
/// (-1 when not even C0 / G0). G^k: C^(k-1) and the k-th derivatives parallel with
/// positive ratio (lecture, "The art of glueing curves").
struct JointContinuity {
  double t = 0.0;
  int c = -1;
  int g = -1;
};

/// One entry per joint (plus the closing joint of a closed curve, at t = domain().hi,
/// when start and end coincide). tol is relative to the magnitude of the derivatives.
std::vector<JointContinuity> analyzeContinuity(const Curve& c, double tol = 1e-9);

}  // namespace ct
