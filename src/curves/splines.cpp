#include "curves/splines.h"

#include "curves/banded_solve.h"
#include "curves/check.h"
#include "curves/construction_input.h"
#include "curves/parameterization.h"
#include "curves/piecewise_bezier_curve.h"

#include <string>

namespace ct {
namespace {

void requireAtLeast(const std::vector<Vec3>& points, std::size_t minimum, const std::string& what) {
  if (points.size() < minimum) {
    throw CurveError("points", "a " + what + " needs at least " + std::to_string(minimum) +
                                   " points, got " + std::to_string(points.size()));
  }
}

void requireOneParamPerPoint(const std::vector<Vec3>& points, const std::vector<double>& params,
                             const std::string& what) {
  if (params.size() != points.size()) {
    throw CurveError(
        "params", "a " + what + " needs one parameter per point: " + std::to_string(points.size()) +
                      " points, " + std::to_string(params.size()) + " params");
  }
}

void requireFiniteVector(const Vec3& v, const std::string& input, const std::string& what) {
  if (!isFinitePoint(v)) throw CurveError(input, what + " must be finite, got " + pointText(v));
}

// Cubic Hermite pieces through points[i] with derivatives m[i] (with respect to
// the global t), written in Bernstein form: b1 = p_i + h m_i / 3,
// b2 = p_{i+1} - h m_{i+1} / 3 with h = t_{i+1} - t_i.
std::vector<BezierPiece> hermitePieces(const std::vector<Vec3>& p, const std::vector<double>& t,
                                       const std::vector<Vec3>& m) {
  CT_CHECK(p.size() == t.size() && p.size() == m.size() && p.size() >= 2);
  std::vector<BezierPiece> pieces(p.size() - 1);
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const double h = t[i + 1] - t[i];
    pieces[i].t0 = t[i];
    pieces[i].t1 = t[i + 1];
    pieces[i].points = {p[i], p[i] + h / 3.0 * m[i], p[i + 1] - h / 3.0 * m[i + 1], p[i + 1]};
  }
  return pieces;
}

// Unknowns: the derivatives m_0..m_n at the points. For a Hermite piece over
// [t_i, t_{i+1}] with h_i and chord slope d_i = (p_{i+1} - p_i) / h_i,
//   q''(t_i+)     = ( 6 d_i - 4 m_i - 2 m_{i+1}) / h_i,
//   q''(t_{i+1}-) = (-6 d_i + 2 m_i + 4 m_{i+1}) / h_i,
//   q'''          = (6 m_i + 6 m_{i+1} - 12 d_i) / h_i^2.
// C2 at an inner point i gives the classic row
//   m_{i-1} / h_{i-1} + 2 (1/h_{i-1} + 1/h_i) m_i + m_{i+1} / h_i = 3 (d_{i-1}/h_{i-1} + d_i/h_i).
struct SplineSystem {
  std::vector<double> sub, diag, sup;
  std::vector<Vec3> rhs;
  explicit SplineSystem(std::size_t n) : sub(n, 0.0), diag(n, 0.0), sup(n, 0.0), rhs(n) {}
};

std::vector<Vec3> openSplineDerivatives(const std::vector<Vec3>& p, const std::vector<double>& t,
                                        const CubicBoundary& boundary) {
  const std::size_t n = p.size() - 1;  // pieces
  std::vector<double> h(n);
  std::vector<Vec3> d(n);
  for (std::size_t i = 0; i < n; ++i) {
    h[i] = t[i + 1] - t[i];
    d[i] = (p[i + 1] - p[i]) / h[i];
  }

  if (boundary.type == SplineBoundary::NotAKnot && n < 3) {
    // Fewer than 4 points: not-a-knot asks for q''' continuous at t_1 and t_{n-1},
    // which with one or two pieces means a single polynomial of degree n through
    // all points: the chord (2 points) or the interpolating parabola (3 points).
    if (n == 1) return {d[0], d[0]};
    // Parabola q(t) = p_0 + d_0 (t - t_0) + D (t - t_0)(t - t_1), D the second divided difference.
    const Vec3 dd = (d[1] - d[0]) / (h[0] + h[1]);
    return {d[0] - dd * h[0], d[0] + dd * h[0], d[0] + dd * (h[0] + 2.0 * h[1])};
  }

  SplineSystem s(n + 1);
  for (std::size_t i = 1; i < n; ++i) {
    s.sub[i] = 1.0 / h[i - 1];
    s.diag[i] = 2.0 * (1.0 / h[i - 1] + 1.0 / h[i]);
    s.sup[i] = 1.0 / h[i];
    s.rhs[i] = 3.0 * (d[i - 1] / h[i - 1] + d[i] / h[i]);
  }
  switch (boundary.type) {
    case SplineBoundary::Natural:
      // q''(t_0) = 0: 2 m_0 + m_1 = 3 d_0; q''(t_n) = 0: m_{n-1} + 2 m_n = 3 d_{n-1}.
      s.diag[0] = 2.0;
      s.sup[0] = 1.0;
      s.rhs[0] = 3.0 * d[0];
      s.sub[n] = 1.0;
      s.diag[n] = 2.0;
      s.rhs[n] = 3.0 * d[n - 1];
      break;
    case SplineBoundary::Clamped:
      s.diag[0] = 1.0;
      s.rhs[0] = boundary.startDerivative;
      s.diag[n] = 1.0;
      s.rhs[n] = boundary.endDerivative;
      break;
    case SplineBoundary::NotAKnot: {
      // q''' continuous at t_1: (m_0 + m_1 - 2 d_0) / h_0^2 = (m_1 + m_2 - 2 d_1) / h_1^2.
      // That row also touches m_2; adding 1/h_1 times the C2 row at t_1 cancels it
      // (a = 1/h_0, b = 1/h_1):  a(a+b) m_0 + (a+b)^2 m_1 = 2a^2 d_0 + 3ab d_0 + b^2 d_1.
      const double a = 1.0 / h[0], b = 1.0 / h[1];
      s.diag[0] = a * (a + b);
      s.sup[0] = (a + b) * (a + b);
      s.rhs[0] = (2.0 * a * a + 3.0 * a * b) * d[0] + b * b * d[1];
      // Mirror image at t_{n-1} (A = 1/h_{n-2}, B = 1/h_{n-1}), m_{n-2} cancelled:
      //   (A+B)^2 m_{n-1} + B(A+B) m_n = A^2 d_{n-2} + (3AB + 2B^2) d_{n-1}.
      const double aa = 1.0 / h[n - 2], bb = 1.0 / h[n - 1];
      s.sub[n] = (aa + bb) * (aa + bb);
      s.diag[n] = bb * (aa + bb);
      s.rhs[n] = aa * aa * d[n - 2] + (3.0 * aa * bb + 2.0 * bb * bb) * d[n - 1];
      break;
    }
    case SplineBoundary::Periodic:
      CT_CHECK(false);
      break;
  }
  return solveTridiagonal(std::move(s.sub), std::move(s.diag), std::move(s.sup), std::move(s.rhs));
}

// Closed list p_0..p_N with p_N == p_0: unknowns m_0..m_{N-1}, m_N = m_0, and the
// C2 row at every point, the neighbours of point 0 being pieces N-1 and 0.
std::vector<Vec3> periodicSplineDerivatives(const std::vector<Vec3>& p,
                                            const std::vector<double>& t) {
  const std::size_t n = p.size() - 1;  // pieces == unknowns
  std::vector<double> h(n);
  std::vector<Vec3> d(n);
  for (std::size_t i = 0; i < n; ++i) {
    h[i] = t[i + 1] - t[i];
    d[i] = (p[i + 1] - p[i]) / h[i];
  }
  SplineSystem s(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t prev = (i + n - 1) % n;
    s.sub[i] = 1.0 / h[prev];
    s.diag[i] = 2.0 * (1.0 / h[prev] + 1.0 / h[i]);
    s.sup[i] = 1.0 / h[i];
    s.rhs[i] = 3.0 * (d[prev] / h[prev] + d[i] / h[i]);
  }
  std::vector<Vec3> m = solveCyclicTridiagonal(std::move(s.sub), std::move(s.diag),
                                               std::move(s.sup), std::move(s.rhs));
  m.push_back(m.front());
  return m;
}

}  // namespace

std::unique_ptr<Curve> makeLinearSpline(std::vector<Vec3> points, std::vector<double> params) {
  const std::string what = "linear spline";
  requireAtLeast(points, 2, what);
  requireFinitePoints(points);
  requireOneParamPerPoint(points, params, what);
  requireIncreasing(params);

  std::vector<BezierPiece> pieces(points.size() - 1);
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    pieces[i] = BezierPiece{params[i], params[i + 1], {points[i], points[i + 1]}};
  }
  NativeForm native;
  native.basis = NativeForm::Basis::Linear;
  native.points = points;
  native.segmentParams = params;
  return std::make_unique<PiecewiseBezierCurve>(
      "linear_spline", std::move(pieces), std::move(points), std::move(params), std::move(native));
}

std::unique_ptr<Curve> makeQuadraticSpline(std::vector<Vec3> points, std::vector<double> params,
                                           const Vec3& startDerivative) {
  const std::string what = "quadratic spline";
  requireAtLeast(points, 2, what);
  requireFinitePoints(points);
  requireOneParamPerPoint(points, params, what);
  requireIncreasing(params);
  requireFiniteVector(startDerivative, "start_derivative",
                      "the quadratic spline's start derivative");

  // A quadratic's mean slope over a piece is its chord slope, (m_i + m_{i+1}) / 2
  // = (p_{i+1} - p_i) / h_i, so the derivatives at the points follow from m_0 by a
  // forward recurrence (a bidiagonal system); the middle Bezier point is p_i + h_i m_i / 2.
  std::vector<BezierPiece> pieces(points.size() - 1);
  Vec3 m = startDerivative;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const double h = params[i + 1] - params[i];
    pieces[i] =
        BezierPiece{params[i], params[i + 1], {points[i], points[i] + 0.5 * h * m, points[i + 1]}};
    m = 2.0 * (points[i + 1] - points[i]) / h - m;
  }
  return std::make_unique<PiecewiseBezierCurve>("quadratic_spline", std::move(pieces),
                                                std::move(points), std::move(params));
}

std::unique_ptr<Curve> makeCubicSpline(std::vector<Vec3> points, std::vector<double> params,
                                       const CubicBoundary& boundary) {
  requireAtLeast(points, 2, "cubic spline");
  requireFinitePoints(points);

  if (boundary.type != SplineBoundary::Periodic) {
    requireOneParamPerPoint(points, params, "cubic spline");
    requireIncreasing(params);
    if (boundary.type == SplineBoundary::Clamped) {
      requireFiniteVector(boundary.startDerivative, "start_derivative",
                          "the clamped cubic spline's start derivative");
      requireFiniteVector(boundary.endDerivative, "end_derivative",
                          "the clamped cubic spline's end derivative");
    }
    const std::vector<Vec3> m = openSplineDerivatives(points, params, boundary);
    std::vector<BezierPiece> pieces = hermitePieces(points, params, m);
    return std::make_unique<PiecewiseBezierCurve>("cubic_spline", std::move(pieces),
                                                  std::move(points), std::move(params));
  }

  // Periodic: the curve runs p_0 .. p_n and back to p_0. When the user already
  // repeated p_0 as the last point (exactly equal), that point is the closure and
  // params has one entry per point; otherwise the closing piece p_n -> p_0 is
  // added and params needs one more entry, the parameter of the return to p_0.
  const bool closedByUser = points.back() == points.front();
  std::vector<Vec3> loop = points;
  if (!closedByUser) loop.push_back(points.front());
  if (params.size() != loop.size()) {
    if (closedByUser) {
      throw CurveError("params",
                       "a periodic cubic spline whose last point equals its first needs "
                       "one parameter per point: " +
                           std::to_string(points.size()) + " points, " +
                           std::to_string(params.size()) + " params");
    }
    throw CurveError(
        "params",
        "a periodic cubic spline whose last point differs from its first needs one "
        "parameter more than points (the last is where the curve returns to point 0): " +
            std::to_string(points.size()) + " points, " + std::to_string(params.size()) +
            " params");
  }
  if (loop.size() < 3) {
    throw CurveError("boundary",
                     "a periodic cubic spline needs at least 2 distinct points, got 1 (its last "
                     "point equals its first)");
  }
  requireIncreasing(params);
  const std::vector<Vec3> m = periodicSplineDerivatives(loop, params);
  std::vector<BezierPiece> pieces = hermitePieces(loop, params, m);
  // Control points are the user's points with their own parameters; the closing
  // parameter (when added) is domain().hi.
  params.resize(points.size());
  return std::make_unique<PiecewiseBezierCurve>("cubic_spline", std::move(pieces),
                                                std::move(points), std::move(params));
}

}  // namespace ct
