#pragma once
// Catmull-Rom splines through p_0..p_n; alpha 0 uniform, 0.5 centripetal, 1 chordal.

#include "curves/curve.h"

namespace ct {

/// Segments p_i -> p_{i+1}; the end segments use reflected phantom points
/// (p_{-1} = 2 p_0 - p_1, p_{n+1} = 2 p_n - p_{n-1}) unless closed. Closed adds
/// the segment p_n -> p_0 and wraps the neighbours (p_{-1} = p_n, p_{n+2} = p_1);
/// a last point exactly equal to the first is taken as that closure, not as a
/// segment. Piece i covers [t_i, t_{i+1}] with t_i the alpha-parameterisation of
/// the points (closed: with p_0 appended) normalised to [0, 1]; controlParams()
/// are those t_i of the given points. Built exactly as cubic Bezier pieces with
/// the Barry-Goldman end tangents, C1 at the points. The native form (alpha == 0
/// only) is Catmull-Rom with the phantom points included: segment i uses
/// native.points[i .. i+3]. kind "catmull_rom".
/// CurveError: "alpha" outside [0, 1]; "points" too few (2 open, 3 distinct closed);
/// "points/i" non-finite, or equal to its predecessor when alpha > 0.
std::unique_ptr<Curve> makeCatmullRom(std::vector<Vec3> points, double alpha = 0.5,
                                      bool closed = false);

}  // namespace ct
