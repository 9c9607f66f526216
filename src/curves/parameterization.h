#pragma once
// Parameter values t_i for interpolating curves.

#include "curves/types.h"

#include <vector>

namespace ct {

enum class Parameterization { Uniform, Chordal, Centripetal };

/// t_i over [0, 1]: uniform i/n; chordal / centripetal the normalised cumulative
/// sums of |p_{i+1} - p_i|^alpha with alpha = 1 / 0.5. Falls back to uniform
/// when all points coincide. Coincident consecutive points (not all) give
/// equal t_i, without dividing by their zero chord; constructions needing
/// strictly increasing params then reject them via requireIncreasing.
/// CurveError("points", ...) for fewer than 2 points, "points/i" for a
/// non-finite point.
std::vector<double> parameterize(const std::vector<Vec3>& points, Parameterization kind);

/// Generalised: exponent alpha >= 0 of the chord length (0 uniform, 0.5 centripetal,
/// 1 chordal); CurveError("alpha", ...) otherwise.
std::vector<double> parameterizeAlpha(const std::vector<Vec3>& points, double alpha);

/// Throws CurveError("params/j", ...) unless params are finite and strictly increasing,
/// j the first offending index, e.g. "params must be strictly increasing: t_3 = 0.5 <= t_2 = 0.5".
void requireIncreasing(const std::vector<double>& params);

}  // namespace ct
