#pragma once
// Per-curve ranges of speed |s(t)| and curvature, so the debug integrator can
// normalise each curve's colours over its own range.

#include "scene/scene_desc.h"

#include <vector>

namespace ct {

/// Minimum and maximum of speed and curvature over a curve's domain.
struct CurveRanges {
  double speedMin = 0.0, speedMax = 0.0;
  double curvatureMin = 0.0, curvatureMax = 0.0;
};

/// Samples the curve at `samples` uniform parameters plus both one-sided limits at every
/// joint (so a curvature jump at a C1 joint is inside the range).
CurveRanges computeCurveRanges(const Curve& curve, int samples = 512);

/// Ranges of every curve of the scene (same order as desc.curves).
std::vector<CurveRanges> computeCurveRanges(const SceneDesc& desc, int samples = 512);

/// (value - lo) / (hi - lo) clamped to [0, 1]; 0.5 when the range is (nearly) empty.
double normalizeInRange(double value, double lo, double hi);

/// Colour-map parameter of a curvature on its curve: g(kappa) = log(kappa + kappaMax / 100)
/// normalised over [g(kappaMin), g(kappaMax)]. Curvature often spans orders of magnitude
/// along one curve (sharp peaks), so a linear map would paint almost everything with the
/// lowest colour; the logarithm shows relative changes, e.g. a jump at a C1 joint, equally
/// well at low and high curvature.
double curvatureColorParam(double kappa, const CurveRanges& ranges);

}  // namespace ct
