#pragma once
// Checks and per-curve settings derived from the drawn geometry: the radius
// versus radius-of-curvature warning for round curves, and the tessellation rate
// that keeps flat (ray-facing) curves free of visible facets.

#include "geometry/curve_buffers.h"
#include "scene/scene_desc.h"

#include <optional>
#include <string>

namespace ct {

/// Warn when r(t) kappa(t) exceeds this: Embree's swept circles need r < 1 / kappa
/// everywhere, and artefacts (pinches, holes on the inside of bends) begin before.
inline constexpr double kRadiusCurvatureLimit = 0.5;

/// Where r(t) kappa(t) is largest over the sampled parameters.
struct CurvatureCheck {
  double ratio = 0.0;  ///< r kappa = r / radius of curvature
  double t = 0.0;
  double radius = 0.0;
  double radiusOfCurvature = 0.0;  ///< infinite where the curve is straight
};
/// Samples 64 parameters per polynomial piece (at least 64, at most 4096) and
/// both one-sided limits at every joint.
CurvatureCheck worstRadiusCurvature(const CurveDesc& desc);

/// The warning for one curve (naming it), or nothing when the check passes or the
/// shape is not round (flat ribbons and linear tubes have no such limit).
std::optional<std::string> radiusCurvatureWarning(const CurveDesc& desc, std::uint32_t index);

/// Embree's flat curves are chains of N ray-facing quads per segment (default 4).
/// N pieces of equal u deviate from a cubic by at most max|p''| / (8 N^2), with
/// max|p''| <= 6 max_i |b_i - 2 b_{i+1} + b_{i+2}| over the Bezier points; we require
/// a quarter pixel at the segment's distance from the camera, i.e.
/// N = ceil(sqrt(max|p''| / (2 pixel))), where a pixel is view height / imageHeight
/// (orthographic) or 2 d tan(fov / 2) / imageHeight at distance d (perspective, d from
/// the eye to the segment's control-point box). The largest N over the curve's
/// segments, clamped to [1, kMaxTessellationRate].
int flatTessellationRate(const CurveBuffers& b, const CameraDesc& camera, int imageHeight);
inline constexpr int kMaxTessellationRate = 64;

/// Bound on how far N equal-u chords per segment stray from the drawn curve:
/// max over segments of max|p''| / (8 N^2) (world units).
double flatChordDeviation(const CurveBuffers& b, int rate);

}  // namespace ct
