#include "curves/presets.h"

#include "curves/check.h"

#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ct {

namespace {

bool isFinite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

/// a composed after b: x -> a(b(x)).
Affine compose(const Affine& a, const Affine& b) {
  Affine r;
  r.linear = a.linear * b.linear;
  r.offset = a.linear * b.offset + a.offset;
  return r;
}

void requirePositive(const char* input, const char* kind, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    std::ostringstream msg;
    msg << kind << " " << input << " must be a positive number, got " << value;
    throw CurveError(input, msg.str());
  }
}

void requireFinitePoint(const char* input, const char* kind, const Vec3& v) {
  if (!isFinite(v)) {
    throw CurveError(input, std::string(kind) + " " + input + " must be a finite vector");
  }
}

/// (r cos 2 pi t, r sin 2 pi t, pitch t) and its derivatives: the circle (pitch 0) and
/// helix in their own frame.
CurveDerivs helixLocal(double radius, double pitch, double t) {
  const double w = 2.0 * glm::pi<double>();
  const double c = std::cos(w * t);
  const double s = std::sin(w * t);
  CurveDerivs d;
  d.p = Vec3(radius * c, radius * s, pitch * t);
  d.d1 = Vec3(-radius * w * s, radius * w * c, pitch);
  d.d2 = Vec3(-radius * w * w * c, -radius * w * w * s, 0.0);
  d.d3 = Vec3(radius * w * w * w * s, -radius * w * w * w * c, 0.0);
  return d;
}

}  // namespace

AnalyticCurve::AnalyticCurve(std::string kind, Function f, Interval domain, Affine frame)
    : m_kind(std::move(kind)), m_f(std::move(f)), m_domain(domain), m_frame(frame) {
  CT_CHECK(m_f != nullptr);
  CT_CHECK(std::isfinite(domain.lo) && std::isfinite(domain.hi) && domain.lo < domain.hi);
}

CurveDerivs AnalyticCurve::evaluate(double t, Side /*side*/) const {
  CurveDerivs d = m_f(std::clamp(t, m_domain.lo, m_domain.hi));
  d.p = m_frame.applyPoint(d.p);
  d.d1 = m_frame.applyVector(d.d1);
  d.d2 = m_frame.applyVector(d.d2);
  d.d3 = m_frame.applyVector(d.d3);
  return d;
}

std::vector<Vec3> AnalyticCurve::controlPoints() const {
  return {evaluate(m_domain.lo).p, evaluate(m_domain.hi).p};
}

std::vector<double> AnalyticCurve::controlParams() const { return {m_domain.lo, m_domain.hi}; }

std::unique_ptr<Curve> AnalyticCurve::transformed(const Affine& a) const {
  return std::make_unique<AnalyticCurve>(m_kind, m_f, m_domain, compose(a, m_frame));
}

std::unique_ptr<Curve> AnalyticCurve::clone() const {
  return std::make_unique<AnalyticCurve>(*this);
}

std::unique_ptr<Curve> makeCircle(const Vec3& center, double radius, const Vec3& normal) {
  requireFinitePoint("center", "circle", center);
  requirePositive("radius", "circle", radius);
  const double len = glm::length(normal);
  if (!isFinite(normal) || !(len > 0.0)) {
    throw CurveError("normal", "circle normal must be a finite non-zero vector");
  }
  // Right-handed frame (u, v, n); for n = +z this is (x, y, z), so the default circle
  // starts at center + (r, 0, 0) and runs counter-clockwise seen from +z.
  const Vec3 n = normal / len;
  const Vec3 u = std::abs(n.y) < 0.9 ? glm::normalize(glm::cross(Vec3(0, 1, 0), n))
                                     : glm::normalize(glm::cross(n, Vec3(1, 0, 0)));
  const Vec3 v = glm::cross(n, u);
  Affine frame;
  frame.linear = glm::dmat3(u, v, n);  // columns
  frame.offset = center;
  return std::make_unique<AnalyticCurve>(
      "circle", [radius](double t) { return helixLocal(radius, 0.0, t); }, Interval{0.0, 1.0},
      frame);
}

std::unique_ptr<Curve> makeHelix(const Vec3& center, double radius, double pitch, double turns) {
  requireFinitePoint("center", "helix", center);
  requirePositive("radius", "helix", radius);
  requirePositive("turns", "helix", turns);
  if (!std::isfinite(pitch)) throw CurveError("pitch", "helix pitch must be a finite number");
  Affine frame;
  frame.offset = center;
  return std::make_unique<AnalyticCurve>(
      "helix", [radius, pitch](double t) { return helixLocal(radius, pitch, t); },
      Interval{0.0, turns}, frame);
}

std::unique_ptr<Curve> makeSpiral(double t0, double t1) {
  if (!std::isfinite(t0) || !std::isfinite(t1) || !(t0 < t1)) {
    std::ostringstream msg;
    msg << "spiral parameter range needs finite t0 < t1, got [" << t0 << ", " << t1 << "]";
    throw CurveError("t1", msg.str());
  }
  return std::make_unique<AnalyticCurve>(
      "spiral",
      [](double t) {
        const double c = std::cos(t);
        const double s = std::sin(t);
        CurveDerivs d;
        d.p = Vec3(t, c, s);
        d.d1 = Vec3(1.0, -s, c);
        d.d2 = Vec3(0.0, -c, -s);
        d.d3 = Vec3(0.0, s, -c);
        return d;
      },
      Interval{t0, t1});
}

}  // namespace ct
