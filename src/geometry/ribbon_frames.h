#pragma once
// Orientation of normal-oriented ribbons: a unit normal n(t) perpendicular to
// the curve's tangent, either from a rotation-minimising frame (no twist about
// the tangent) or from a fixed up vector.

#include "curves/curve.h"

#include <vector>

namespace ct {

/// Unit tangent at t; falls back to the acceleration direction where the speed
/// vanishes, and to +x for a degenerate (constant) curve.
Vec3 unitTangent(const Curve& c, double t, Side side = Side::Right);

/// Rotation-minimising frame by the double-reflection method (Wang, Juettler,
/// Zheng, Liu 2008): the frame vector at `samples + 1` uniform parameters, started
/// perpendicular to the first tangent (from `start` when it is not parallel to it).
struct RotationMinimisingFrame {
  std::vector<double> params;
  std::vector<Vec3> normals;  ///< unit, perpendicular to the tangent at params[i]
};
RotationMinimisingFrame rotationMinimisingFrame(const Curve& c, int samples, const Vec3& start);

/// The ribbon normal at each parameter (clamped to the domain). up == 0: the
/// rotation-minimising frame, interpolated between its samples; otherwise up made
/// perpendicular to the local tangent (the ribbon faces `up`), falling back to the
/// frame where the tangent is parallel to up. On a closed curve the frame need not
/// close up (its holonomy), so a ribbon may show a twist seam at t = domain().lo.
std::vector<Vec3> ribbonNormals(const Curve& c, const std::vector<double>& params, const Vec3& up);

}  // namespace ct
