#include "geometry/curve_buffers.h"

#include "curves/check.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace ct {

namespace {

glm::dvec4 toDouble(const glm::vec4& v) { return glm::dvec4(v); }

/// The four Bezier control values of a segment from its basis control values c.
/// Rows are the basis-change matrices M_basis M_B^-1 written out:
/// B-spline (uniform cubic): b0 = (c0 + 4 c1 + c2)/6, b1 = (2 c1 + c2)/3, b2 = (c1 + 2 c2)/3,
///   b3 = (c1 + 4 c2 + c3)/6;  Catmull-Rom (tangent (c2 - c0)/2 at c1): b0 = c1,
///   b1 = c1 + (c2 - c0)/6, b2 = c2 - (c3 - c1)/6, b3 = c2;  Hermite (c0, c1 points,
///   m0, m1 derivatives in u): b1 = c0 + m0/3, b2 = c1 - m1/3.
std::array<glm::dvec4, 4> toBezier(CurveBasis basis, const std::array<glm::dvec4, 4>& c) {
  switch (basis) {
    case CurveBasis::Linear:
      return {c[0], c[0] + (c[1] - c[0]) / 3.0, c[0] + 2.0 * (c[1] - c[0]) / 3.0, c[1]};
    case CurveBasis::Bezier:
      return c;
    case CurveBasis::BSpline:
      return {(c[0] + 4.0 * c[1] + c[2]) / 6.0, (2.0 * c[1] + c[2]) / 3.0,
              (c[1] + 2.0 * c[2]) / 3.0, (c[1] + 4.0 * c[2] + c[3]) / 6.0};
    case CurveBasis::CatmullRom:
      return {c[1], c[1] + (c[2] - c[0]) / 6.0, c[2] - (c[3] - c[1]) / 6.0, c[2]};
    case CurveBasis::Hermite:
      // c = (p0, p1, m0, m1) for this basis (see gather()).
      return {c[0], c[0] + c[2] / 3.0, c[1] - c[3] / 3.0, c[1]};
  }
  return c;
}

/// Control values of segment `segment` in its own basis, from a per-vertex array.
template <class Get>
std::array<glm::dvec4, 4> gather(const CurveBuffers& b, std::size_t segment, Get get) {
  CT_CHECK(segment < b.indices.size());
  const std::size_t i = b.indices[segment];
  std::array<glm::dvec4, 4> c{};
  switch (b.basis) {
    case CurveBasis::Linear:
      CT_CHECK(i + 1 < b.vertices.size());
      c[0] = get(i);
      c[1] = get(i + 1);
      break;
    case CurveBasis::Hermite:
      CT_CHECK(i + 1 < b.vertices.size() && i + 1 < b.tangents.size());
      c[0] = get(i);
      c[1] = get(i + 1);
      break;
    default:
      CT_CHECK(i + 3 < b.vertices.size());
      for (std::size_t k = 0; k < 4; ++k) c[k] = get(i + k);
  }
  return c;
}

struct Bezier4Eval {
  glm::dvec4 p, d1, d2;
};

/// Cubic Bezier value and first two u-derivatives (hodograph form).
Bezier4Eval evalBezier4(const std::array<glm::dvec4, 4>& b, double u) {
  const double v = 1.0 - u;
  Bezier4Eval e;
  e.p = v * v * v * b[0] + 3.0 * v * v * u * b[1] + 3.0 * v * u * u * b[2] + u * u * u * b[3];
  e.d1 = 3.0 * (v * v * (b[1] - b[0]) + 2.0 * v * u * (b[2] - b[1]) + u * u * (b[3] - b[2]));
  e.d2 = 6.0 * (v * (b[2] - 2.0 * b[1] + b[0]) + u * (b[3] - 2.0 * b[2] + b[1]));
  return e;
}

SegmentPoint segmentPointOf(const Bezier4Eval& e) {
  SegmentPoint s;
  s.p = Vec3(e.p);
  s.d1 = Vec3(e.d1);
  s.d2 = Vec3(e.d2);
  s.r = e.p.w;
  s.dr = e.d1.w;
  return s;
}

}  // namespace

std::size_t CurveBuffers::bytes() const {
  return vertices.size() * sizeof(glm::vec4) + tangents.size() * sizeof(glm::vec4) +
         normals.size() * sizeof(glm::vec4) + indices.size() * sizeof(std::uint32_t) +
         flags.size() + segmentRange.size() * sizeof(ParamRange);
}

std::array<glm::dvec4, 4> segmentBezier(const CurveBuffers& b, std::size_t segment) {
  std::array<glm::dvec4, 4> c = gather(b, segment, [&](std::size_t k) { return toDouble(b.vertices[k]); });
  if (b.basis == CurveBasis::Hermite) {
    const std::size_t i = b.indices[segment];
    c[2] = toDouble(b.tangents[i]);
    c[3] = toDouble(b.tangents[i + 1]);
  }
  return toBezier(b.basis, c);
}

CurveBuffers emptyLike(const CurveBuffers& b) {
  CurveBuffers out;
  out.curveIndex = b.curveIndex;
  out.basis = b.basis;
  out.style = b.style;
  out.source = b.source;
  out.exact = b.exact;
  out.maxError = b.maxError;
  out.tolerance = b.tolerance;
  out.minRadius = b.minRadius;
  out.maxRadius = b.maxRadius;
  return out;
}

CurveBuffers emptyBezierLike(const CurveBuffers& b) {
  CurveBuffers out = emptyLike(b);
  out.basis = CurveBasis::Bezier;
  return out;
}

SegmentPoint evaluateSegment(const CurveBuffers& b, std::size_t segment, double u) {
  return evaluateBezierSegment(segmentBezier(b, segment), u);
}

SegmentPoint evaluateBezierSegment(const std::array<glm::dvec4, 4>& bz, double u) {
  return segmentPointOf(evalBezier4(bz, u));
}

Vec3 segmentNormal(const CurveBuffers& b, std::size_t segment, double u) {
  if (b.style != CurveStyle::NormalOriented || b.normals.empty()) return Vec3(0.0);
  std::array<glm::dvec4, 4> c = gather(b, segment, [&](std::size_t k) { return glm::dvec4(glm::dvec3(glm::vec3(b.normals[k])), 0.0); });
  if (b.basis == CurveBasis::Hermite) {
    // Normal-oriented Hermite ribbons are never produced (see curve_lowering.cpp).
    c[2] = c[3] = glm::dvec4(0.0);
  }
  return Vec3(evalBezier4(toBezier(b.basis, c), u).p);
}

double projectOntoSegment(const CurveBuffers& b, std::size_t segment, const Vec3& x, double u0) {
  return projectOntoBezier(segmentBezier(b, segment), x, u0);
}

double projectOntoBezier(const std::array<glm::dvec4, 4>& bz, const Vec3& x, double u0) {
  return footOnBezier(bz, x, u0).u;
}

BezierFoot footOnBezier(const std::array<glm::dvec4, 4>& bz, const Vec3& x, double u0) {
  double u = std::clamp(u0, 0.0, 1.0);
  for (int iter = 0; iter < 12; ++iter) {
    const Bezier4Eval e = evalBezier4(bz, u);
    const Vec3 p(e.p), d1(e.d1), d2(e.d2);
    const Vec3 w = x - p;
    const double f = glm::dot(w, d1);
    const double speed2 = glm::dot(d1, d1);
    if (!(speed2 > 0.0)) return {u, segmentPointOf(e)};
    // Newton on f(u) = (x - p(u)) . p'(u); where f' >= 0 (x beyond the centre of
    // curvature) fall back to the Gauss-Newton slope -|p'|^2, which always descends.
    double fp = -speed2 + glm::dot(w, d2);
    if (!(fp < -0.25 * speed2)) fp = -speed2;
    const double next = std::clamp(u - f / fp, 0.0, 1.0);
    // Newton converges quadratically, so a step this small is about how far u is from
    // the foot (the fallback's steps only arise beyond the centre of curvature, where
    // the nearest point is a poor guide anyway; at an end the clamp makes the step zero).
    if (std::abs(next - u) < kFootTolerance) return {u, segmentPointOf(e)};
    u = next;
  }
  return {u, segmentPointOf(evalBezier4(bz, u))};
}

const char* basisName(CurveBasis basis) {
  switch (basis) {
    case CurveBasis::Linear: return "linear";
    case CurveBasis::Bezier: return "bezier";
    case CurveBasis::BSpline: return "bspline";
    case CurveBasis::Hermite: return "hermite";
    case CurveBasis::CatmullRom: return "catmull_rom";
  }
  return "?";
}

const char* styleName(CurveStyle style) {
  switch (style) {
    case CurveStyle::Round: return "round";
    case CurveStyle::Flat: return "flat";
    case CurveStyle::NormalOriented: return "normal_oriented";
    case CurveStyle::Cone: return "cone";
  }
  return "?";
}

}  // namespace ct
