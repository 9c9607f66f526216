#include "geometry/ribbon_frames.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace ct {

namespace {

/// Samples of the frame along the whole curve: enough that the double-reflection
/// error (O(h^4) per step, Wang et al.) is far below anything visible.
constexpr int kFrameSamples = 512;

/// Any unit vector perpendicular to unit t, preferring `hint`.
Vec3 perpendicular(const Vec3& t, const Vec3& hint) {
  Vec3 v = hint - glm::dot(hint, t) * t;
  if (glm::length(v) > 1e-6 * glm::length(hint) && glm::length(hint) > 0.0) return glm::normalize(v);
  // The axis least aligned with t.
  const Vec3 a = std::abs(t.x) < std::abs(t.y) ? (std::abs(t.x) < std::abs(t.z) ? Vec3(1, 0, 0) : Vec3(0, 0, 1))
                                              : (std::abs(t.y) < std::abs(t.z) ? Vec3(0, 1, 0) : Vec3(0, 0, 1));
  return glm::normalize(a - glm::dot(a, t) * t);
}

}  // namespace

Vec3 unitTangent(const Curve& c, double t, Side side) {
  const CurveDerivs d = c.evaluate(t, side);
  const double s = glm::length(d.d1);
  if (s > 0.0) return d.d1 / s;
  if (glm::length(d.d2) > 0.0) return glm::normalize(d.d2);
  return Vec3(1.0, 0.0, 0.0);
}

RotationMinimisingFrame rotationMinimisingFrame(const Curve& c, int samples, const Vec3& start) {
  samples = std::max(samples, 1);
  const Interval dom = c.domain();
  RotationMinimisingFrame f;
  f.params.resize(static_cast<std::size_t>(samples) + 1);
  f.normals.resize(f.params.size());
  Vec3 x0 = c.position(dom.lo);
  Vec3 t0 = unitTangent(c, dom.lo);
  Vec3 r0 = perpendicular(t0, start);
  f.params[0] = dom.lo;
  f.normals[0] = r0;
  for (int i = 1; i <= samples; ++i) {
    const double t = i == samples ? dom.hi : dom.lo + dom.length() * i / samples;
    const Side side = i == samples ? Side::Left : Side::Right;
    const Vec3 x1 = c.evaluate(t, side).p;
    const Vec3 t1 = unitTangent(c, t, side);
    // Reflect in the plane bisecting x0 x1, then in the plane that maps the
    // reflected tangent onto t1; the composition carries r0 without twist.
    Vec3 r1 = r0;
    const Vec3 v1 = x1 - x0;
    const double c1 = glm::dot(v1, v1);
    Vec3 tL = t0;
    if (c1 > 0.0) {
      r1 = r0 - (2.0 / c1) * glm::dot(v1, r0) * v1;
      tL = t0 - (2.0 / c1) * glm::dot(v1, t0) * v1;
    }
    const Vec3 v2 = t1 - tL;
    const double c2 = glm::dot(v2, v2);
    if (c2 > 0.0) r1 = r1 - (2.0 / c2) * glm::dot(v2, r1) * v2;
    r1 = perpendicular(t1, r1);  // removes rounding drift (and handles cusps)
    f.params[static_cast<std::size_t>(i)] = t;
    f.normals[static_cast<std::size_t>(i)] = r1;
    x0 = x1;
    t0 = t1;
    r0 = r1;
  }
  return f;
}

std::vector<Vec3> ribbonNormals(const Curve& c, const std::vector<double>& params, const Vec3& up) {
  const Interval dom = c.domain();
  const bool haveUp = glm::length(up) > 0.0;
  RotationMinimisingFrame frame;
  auto frameAt = [&](double t, const Vec3& tangent) {
    if (frame.params.empty()) frame = rotationMinimisingFrame(c, kFrameSamples, haveUp ? up : Vec3(0.0));
    const std::size_t n = frame.params.size();
    const double s = dom.length() > 0.0 ? (t - dom.lo) / dom.length() * static_cast<double>(n - 1) : 0.0;
    const std::size_t k = std::min(static_cast<std::size_t>(std::max(s, 0.0)), n - 2);
    const double w = std::clamp(s - static_cast<double>(k), 0.0, 1.0);
    return perpendicular(tangent, (1.0 - w) * frame.normals[k] + w * frame.normals[k + 1]);
  };
  std::vector<Vec3> out;
  out.reserve(params.size());
  for (double t : params) {
    const double tc = std::clamp(t, dom.lo, dom.hi);
    const Vec3 tangent = unitTangent(c, tc);
    if (haveUp) {
      const Vec3 u = glm::normalize(up);
      const Vec3 v = u - glm::dot(u, tangent) * tangent;
      if (glm::length(v) > 1e-3) {
        out.push_back(glm::normalize(v));
        continue;
      }
    }
    out.push_back(frameAt(tc, tangent));
  }
  return out;
}

}  // namespace ct
