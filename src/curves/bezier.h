#pragma once
// Bezier curves of any degree in Bernstein form (control points b_0..b_n, u in [0, 1]).

#include "curves/curve.h"

#include <span>
#include <utility>

namespace ct {

/// Binomial(n, i) (1-u)^(n-i) u^i.
double bernstein(int n, int i, double u);
/// Point at u by de Casteljau's algorithm.
Vec3 deCasteljau(const std::vector<Vec3>& points, double u);
/// Control points of the two halves [0, u] and [u, 1].
std::pair<std::vector<Vec3>, std::vector<Vec3>> subdivideBezier(const std::vector<Vec3>& points,
                                                                double u);
/// The same curve with degree n + 1.
std::vector<Vec3> elevateBezier(const std::vector<Vec3>& points);
/// Control points of the derivative curve (hodograph): n (b_{i+1} - b_i), degree n - 1.
std::vector<Vec3> bezierHodograph(const std::vector<Vec3>& points);
/// The control points' bounding box, which contains the curve (convex-hull property).
Aabb bezierHullBounds(const std::vector<Vec3>& points);
/// Position and derivatives (with respect to u) up to third order.
CurveDerivs evaluateBezier(std::span<const Vec3> points, double u);

}  // namespace ct
