#include "render/curve_ranges.h"


#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ct {

namespace {

double curvatureAt(const CurveDerivs& d) {
  // |p' x p''| / |p'|^3, as in curves/analysis.h, but from the one-sided derivatives we already have.
  const double speed = glm::length(d.d1);
  if (!(speed > 0.0)) return 0.0;
  return glm::length(glm::cross(d.d1, d.d2)) / (speed * speed * speed);
}

}  // namespace

CurveRanges computeCurveRanges(const Curve& curve, int samples) {
  CurveRanges r;
  r.speedMin = r.curvatureMin = std::numeric_limits<double>::infinity();
  r.speedMax = r.curvatureMax = -std::numeric_limits<double>::infinity();
  const auto add = [&r](const CurveDerivs& d) {
    const double s = glm::length(d.d1);
    const double k = curvatureAt(d);
    if (std::isfinite(s)) {
      r.speedMin = std::min(r.speedMin, s);
      r.speedMax = std::max(r.speedMax, s);
    }
    if (std::isfinite(k)) {
      r.curvatureMin = std::min(r.curvatureMin, k);
      r.curvatureMax = std::max(r.curvatureMax, k);
    }
  };
  const Interval dom = curve.domain();
  const int n = std::max(samples, 2);
  for (int i = 0; i < n; ++i) {
    const double t = dom.lo + dom.length() * static_cast<double>(i) / (n - 1);
    add(curve.evaluate(t));
  }
  for (double tj : curve.joints()) {
    add(curve.evaluate(tj, Side::Left));
    add(curve.evaluate(tj, Side::Right));
  }
  if (!(r.speedMin <= r.speedMax)) r.speedMin = r.speedMax = 0.0;
  if (!(r.curvatureMin <= r.curvatureMax)) r.curvatureMin = r.curvatureMax = 0.0;
  return r;
}

std::vector<CurveRanges> computeCurveRanges(const SceneDesc& desc, int samples) {
  std::vector<CurveRanges> ranges;
  ranges.reserve(desc.curves.size());
  for (const CurveDesc& c : desc.curves) {
    ranges.push_back(c.curve ? computeCurveRanges(*c.curve, samples) : CurveRanges{});
  }
  return ranges;
}

double normalizeInRange(double value, double lo, double hi) {
  const double span = hi - lo;
  if (!(span > 1e-12 * std::max(1.0, std::abs(hi)))) return 0.5;
  return std::clamp((value - lo) / span, 0.0, 1.0);
}

}  // namespace ct

namespace ct {

double curvatureColorParam(double kappa, const CurveRanges& r) {
  const double eps = std::max(r.curvatureMax * 1e-2, 1e-300);
  const auto g = [eps](double k) { return std::log(std::max(k, 0.0) + eps); };
  return normalizeInRange(g(kappa), g(r.curvatureMin), g(r.curvatureMax));
}

}  // namespace ct
