#include "curves/trajectories.h"

#include "curves/check.h"
#include "curves/piecewise_bezier_curve.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace ct {

namespace {

bool isFinite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void requireFiniteVector(const char* input, const char* kind, const Vec3& v) {
  if (!isFinite(v)) {
    throw CurveError(input, std::string(kind) + " " + input + " must be a finite vector");
  }
}

void requireDuration(const char* kind, double duration) {
  if (!std::isfinite(duration) || duration <= 0.0) {
    std::ostringstream msg;
    msg << kind << " duration must be a positive number of seconds, got " << duration;
    throw CurveError("duration", msg.str());
  }
}

/// phi1(x) = (1 - e^-x) / x and phi2(x) = (x - 1 + e^-x) / x^2, so that with x = k t
/// (1 - e^-kt) / k = t phi1(kt) and (kt - 1 + e^-kt) / k^2 = t^2 phi2(kt). Near x = 0 both
/// are evaluated by their Taylor series sum_n (-x)^n / (n+1)! and sum_n (-x)^n / (n+2)!,
/// which makes k == 0 (the ballistic limit) exact and avoids the cancellation of the
/// closed forms for small x.
struct DragFactors {
  double e = 1.0;     ///< e^-x
  double phi1 = 1.0;  ///< (1 - e^-x) / x
  double phi2 = 0.5;  ///< (x - 1 + e^-x) / x^2
};

DragFactors dragFactors(double x) {
  DragFactors f;
  f.e = std::exp(-x);
  if (x < 0.1) {
    // 16 terms: the first omitted one is below 0.1^16 / 17! ~ 3e-31 relative.
    double term1 = 1.0;  // (-x)^n / (n+1)!
    double term2 = 0.5;  // (-x)^n / (n+2)!
    f.phi1 = 0.0;
    f.phi2 = 0.0;
    for (int n = 0; n < 16; ++n) {
      f.phi1 += term1;
      f.phi2 += term2;
      term1 *= -x / (n + 2);
      term2 *= -x / (n + 3);
    }
  } else {
    const double em1 = std::expm1(-x);  // e^-x - 1 without cancellation
    f.phi1 = -em1 / x;
    f.phi2 = (x + em1) / (x * x);
  }
  return f;
}

/// a composed after b: x -> a(b(x)).
Affine compose(const Affine& a, const Affine& b) {
  Affine r;
  r.linear = a.linear * b.linear;
  r.offset = a.linear * b.offset + a.offset;
  return r;
}

}  // namespace

std::unique_ptr<Curve> makeBallistic(const Vec3& p0, const Vec3& v0, const Vec3& gravity,
                                     double duration) {
  requireFiniteVector("p0", "ballistic", p0);
  requireFiniteVector("v0", "ballistic", v0);
  requireFiniteVector("gravity", "ballistic", gravity);
  requireDuration("ballistic", duration);

  // Quadratic Bernstein form over u = t / T: b0 = p(0), b1 = p0 + v0 T / 2 (so that
  // p'(0) = 2 (b1 - b0) / T = v0), b2 = p(T). Then p''= 2 (b2 - 2 b1 + b0) / T^2 = g.
  const double T = duration;
  BezierPiece piece;
  piece.t0 = 0.0;
  piece.t1 = T;
  const Vec3 end = p0 + v0 * T + 0.5 * gravity * T * T;
  piece.points = {p0, p0 + 0.5 * T * v0, end};

  // The user gave the start (and, through v0, g and T, the end): those are the control
  // points that per-point attributes such as the radius are spread between.
  return std::make_unique<PiecewiseBezierCurve>("ballistic", std::vector<BezierPiece>{piece},
                                                std::vector<Vec3>{p0, end},
                                                std::vector<double>{0.0, T});
}

DragTrajectory::DragTrajectory(const Vec3& p0, const Vec3& v0, const Vec3& gravity, double drag,
                               double duration)
    : m_p0(p0), m_v0(v0), m_gravity(gravity), m_drag(drag), m_duration(duration) {
  requireFiniteVector("p0", "drag_trajectory", p0);
  requireFiniteVector("v0", "drag_trajectory", v0);
  requireFiniteVector("gravity", "drag_trajectory", gravity);
  if (!std::isfinite(drag) || drag < 0.0) {
    std::ostringstream msg;
    msg << "drag_trajectory drag coefficient must be a finite number >= 0 (1/s), got " << drag;
    throw CurveError("drag", msg.str());
  }
  requireDuration("drag_trajectory", duration);
}

CurveDerivs DragTrajectory::evaluate(double t, Side /*side*/) const {
  t = std::clamp(t, 0.0, m_duration);
  const double k = m_drag;
  const DragFactors f = dragFactors(k * t);
  // p(t) = p0 + (g/k) t + (v0 - g/k)(1 - e^-kt)/k rewritten without g/k:
  //      = p0 + v0 t phi1 + g t^2 phi2,
  // v(t) = g/k + (v0 - g/k) e^-kt = v0 e^-kt + g t phi1,
  // a(t) = g - k v = (g - k v0) e^-kt,   jerk = -k a(t).
  CurveDerivs d;
  d.p = m_p0 + m_v0 * (t * f.phi1) + m_gravity * (t * t * f.phi2);
  d.d1 = m_v0 * f.e + m_gravity * (t * f.phi1);
  d.d2 = (m_gravity - k * m_v0) * f.e;
  d.d3 = -k * d.d2;
  d.p = m_frame.applyPoint(d.p);
  d.d1 = m_frame.applyVector(d.d1);
  d.d2 = m_frame.applyVector(d.d2);
  d.d3 = m_frame.applyVector(d.d3);
  return d;
}

std::vector<Vec3> DragTrajectory::controlPoints() const {
  return {evaluate(0.0).p, evaluate(m_duration).p};
}

std::vector<double> DragTrajectory::controlParams() const { return {0.0, m_duration}; }

std::unique_ptr<Curve> DragTrajectory::transformed(const Affine& a) const {
  auto copy = std::make_unique<DragTrajectory>(*this);
  copy->m_frame = compose(a, m_frame);
  return copy;
}

std::unique_ptr<Curve> DragTrajectory::clone() const {
  return std::make_unique<DragTrajectory>(*this);
}

}  // namespace ct
