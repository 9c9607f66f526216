#pragma once
// Catmull-Rom splines through p_0..p_n; alpha 0 uniform, 0.5 centripetal, 1 chordal.

#include "curves/curve.h"

namespace ct {

/// Segments p_i -> p_{i+1}; the end segments use reflected phantom points
/// (p_{-1} = 2 p_0 - p_1) unless closed. Piece i covers [t_i, t_{i+1}] with t_i the
/// alpha-parameterisation normalised to [0, 1]. Built exactly as cubic Bezier
/// pieces (Barry-Goldman tangents); the native form is Catmull-Rom for alpha == 0.
std::unique_ptr<Curve> makeCatmullRom(std::vector<Vec3> points, double alpha = 0.5,
                                      bool closed = false);

}  // namespace ct
