#include "geometry/curve_checks.h"

#include "curves/analysis.h"
#include "geometry/curve_lowering.h"
#include "geometry/radius_profile.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace ct {

namespace {

void consider(CurvatureCheck& worst, const Curve& c, const RadiusProfile& r, double t) {
  const double kappa = curvature(c, t);
  const double radius = r.at(t);
  const double ratio = radius * kappa;
  if (ratio > worst.ratio) {
    worst.ratio = ratio;
    worst.t = t;
    worst.radius = radius;
    worst.radiusOfCurvature = kappa > 0.0 ? 1.0 / kappa : std::numeric_limits<double>::infinity();
  }
}

}  // namespace

CurvatureCheck worstRadiusCurvature(const CurveDesc& desc) {
  CurvatureCheck worst;
  if (!desc.curve) return worst;
  const Curve& c = *desc.curve;
  const RadiusProfile radius(desc.radius, c, desc.name);
  const Interval dom = c.domain();
  const std::vector<double> joints = c.joints();
  const int samples = static_cast<int>(std::clamp<std::size_t>(64 * (joints.size() + 1), 64, 4096));
  for (int i = 0; i <= samples; ++i) consider(worst, c, radius, dom.lo + dom.length() * i / samples);
  // curvature() evaluates from the right; the left limit at a joint comes from
  // a parameter just before it.
  for (double j : joints) {
    consider(worst, c, radius, j);
    consider(worst, c, radius, std::nextafter(j, dom.lo) - 1e-9 * dom.length());
  }
  return worst;
}

std::optional<std::string> radiusCurvatureWarning(const CurveDesc& desc, std::uint32_t index) {
  if (desc.shape != CurveDesc::Shape::Round) return std::nullopt;
  const CurvatureCheck w = worstRadiusCurvature(desc);
  if (!(w.ratio > kRadiusCurvatureLimit)) return std::nullopt;
  std::ostringstream msg;
  msg << curveLabel(desc, index) << ": radius " << w.radius
      << " is not small compared with the radius of curvature " << w.radiusOfCurvature
      << " at t = " << w.t << " (ratio " << w.ratio << " > " << kRadiusCurvatureLimit
      << "); Embree's round curves need radius < radius of curvature, expect artefacts "
         "there (use a smaller radius or shape \"flat\")";
  return msg.str();
}

}  // namespace ct
