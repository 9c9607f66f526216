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

/// 6 max_i |b_i - 2 b_{i+1} + b_{i+2}|: bounds |p''(u)| of a cubic Bezier.
double secondDerivativeBound(const std::array<glm::dvec4, 4>& bz) {
  double d2 = 0.0;
  for (std::size_t i = 0; i < 2; ++i) {
    d2 = std::max(d2, 6.0 * glm::length(Vec3(bz[i]) - 2.0 * Vec3(bz[i + 1]) + Vec3(bz[i + 2])));
  }
  return d2;
}

/// Shortest distance from p to the box (0 inside).
double distanceToBox(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  const Vec3 q = glm::max(lo - p, glm::max(Vec3(0.0), p - hi));
  return glm::length(q);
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

int flatTessellationRate(const CurveBuffers& b, const CameraDesc& camera, int imageHeight) {
  if (imageHeight <= 0) imageHeight = 512;
  const double tanHalf = std::tan(0.5 * camera.fov * 3.14159265358979323846 / 180.0);
  double rate = 1.0;
  for (std::size_t s = 0; s < b.segmentCount(); ++s) {
    const auto bz = segmentBezier(b, s);
    const double d2 = secondDerivativeBound(bz);
    Vec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (const glm::dvec4& q : bz) {
      lo = glm::min(lo, Vec3(q));
      hi = glm::max(hi, Vec3(q));
    }
    if (!(d2 > 0.0)) continue;  // straight: one quad is exact
    double pixel = 0.0;
    if (camera.type == CameraDesc::Type::Orthographic) {
      pixel = camera.height / imageHeight;
    } else {
      pixel = 2.0 * distanceToBox(camera.eye, lo, hi) * tanHalf / imageHeight;
    }
    if (!(pixel > 0.0)) return kMaxTessellationRate;  // the eye touches the curve
    rate = std::max(rate, std::ceil(std::sqrt(d2 / (2.0 * pixel))));
    if (rate >= kMaxTessellationRate) return kMaxTessellationRate;
  }
  return static_cast<int>(rate);
}

double flatChordDeviation(const CurveBuffers& b, int rate) {
  const double n = std::max(rate, 1);
  double dev = 0.0;
  for (std::size_t s = 0; s < b.segmentCount(); ++s) {
    dev = std::max(dev, secondDerivativeBound(segmentBezier(b, s)) / (8.0 * n * n));
  }
  return dev;
}

}  // namespace ct
