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

}  // namespace ct
