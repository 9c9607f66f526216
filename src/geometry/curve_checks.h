#pragma once
// The radius versus radius-of-curvature check of round curves.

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

}  // namespace ct
