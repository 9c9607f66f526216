#pragma once
// Keeping flat (ray-facing) curves free of visible facets. Embree draws a flat
// curve segment as N ray-facing quads along equal steps of u (rtcSetGeometry-
// TessellationRate, default 4), and, as measured with Embree 3.13.5, ignores any
// rate above 16. The rule here:
//   N pieces of equal u deviate from a cubic by at most max|p''| / (8 N^2), with
//   max|p''| <= 6 max_i |b_i - 2 b_{i+1} + b_{i+2}| over its Bezier points. We ask
//   for a quarter pixel at the segment's distance from the camera, i.e.
//   N = ceil(sqrt(max|p''| / (2 pixel))), a pixel being view height / imageHeight
//   (orthographic) or 2 d tan(fov / 2) / imageHeight at distance d (perspective, d
//   from the eye to the segment's control-point box; depth of field ignored).
// Segments that would need more than 16 quads are split into k Bezier pieces
// (exactly, the drawn curve does not change), each needing 1/k as many.

#include "geometry/curve_buffers.h"
#include "scene/scene_desc.h"

namespace ct {

/// The largest rate Embree 3.13 honours.
inline constexpr int kMaxTessellationRate = 16;
/// At most this many pieces per original segment (then facets may show).
inline constexpr int kMaxFlatSplits = 64;

/// Quads segment `s` needs by the rule above (not clamped; 1 for straight segments).
int requiredTessellation(const CurveBuffers& b, std::size_t s, const CameraDesc& camera, int imageHeight);

/// The rate for the whole curve: the largest requirement, clamped to [1, kMaxTessellationRate].
int flatTessellationRate(const CurveBuffers& b, const CameraDesc& camera, int imageHeight);

/// Splits the segments that need more than kMaxTessellationRate quads (the curve
/// becomes a chain of Bezier segments over the same parameter ranges) and returns
/// the rate to set. Only for flat cubic curves; linear ones are returned unchanged (rate 1).
int prepareFlatCurve(CurveBuffers& b, const CameraDesc& camera, int imageHeight);

/// Bound on how far `rate` equal-u chords per segment stray from the drawn curve:
/// max over segments of max|p''| / (8 rate^2) (world units).
double flatChordDeviation(const CurveBuffers& b, int rate);

/// 6 max_i |b_i - 2 b_{i+1} + b_{i+2}| over the axis (x, y, z): bounds |p''(u)| of a cubic Bezier.
double secondDerivativeBound(const std::array<glm::dvec4, 4>& bz);

/// World size of a pixel at the control-point box of a Bezier piece (x, y, z, r), as the rule
/// above measures it; 0 when the eye is inside the box.
double pixelSizeAt(const std::array<glm::dvec4, 4>& bz, const CameraDesc& camera, int imageHeight);

/// Control points of the piece [a, b] of a cubic Bezier (x, y, z, r), by blossoming.
std::array<glm::dvec4, 4> bezierPiece(const std::array<glm::dvec4, 4>& bz, double a, double b);

}  // namespace ct
