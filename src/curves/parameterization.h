#pragma once
// Parameter values t_i for interpolating curves.

#include "curves/types.h"

#include <vector>

namespace ct {

enum class Parameterization { Uniform, Chordal, Centripetal };

/// t_i over [0, 1]: uniform i/n; chordal / centripetal the normalised cumulative
/// sums of |p_{i+1} - p_i|^alpha with alpha = 1 / 0.5. Falls back to uniform
/// when all points coincide. CurveError("points", ...) for fewer than 2 points.
std::vector<double> parameterize(const std::vector<Vec3>& points, Parameterization kind);

/// Generalised: exponent alpha of the chord length (0 uniform, 0.5 centripetal, 1 chordal).
std::vector<double> parameterizeAlpha(const std::vector<Vec3>& points, double alpha);

/// Throws CurveError("params/j", ...) unless params are finite and strictly increasing.
void requireIncreasing(const std::vector<double>& params);

}  // namespace ct
