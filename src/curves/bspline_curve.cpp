#include "curves/bspline_curve.h"

#include "curves/bezier.h"
#include "curves/check.h"
#include "curves/construction_input.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace ct {
namespace {

constexpr int kMaxDegree = 5;

std::string degreeName(int degree) { return "degree-" + std::to_string(degree) + " B-spline"; }

void requireDegree(int degree) {
  if (degree < 1 || degree > kMaxDegree) {
    throw CurveError("degree",
                     "B-spline degree must be between 1 and 5, got " + std::to_string(degree));
  }
}

void requireOpenPointCount(std::size_t count, int degree) {
  if (count < static_cast<std::size_t>(degree) + 1) {
    throw CurveError("points", "a " + degreeName(degree) + " needs at least " +
                                   std::to_string(degree + 1) + " control points, got " +
                                   std::to_string(count));
  }
}

std::string knotName(std::size_t j) { return "k_" + std::to_string(j); }

// Explicit knot vector checks: count n + p + 2, finite, non-decreasing, no value
// repeated more than p + 1 times (a basis function would vanish identically),
// non-empty valid domain [k_p, k_{n+1}].
void validateKnots(const std::vector<double>& knots, std::size_t pointCount, int degree) {
  const std::size_t p = static_cast<std::size_t>(degree);
  const std::size_t expected = pointCount + p + 1;
  if (knots.size() != expected) {
    throw CurveError("knots", "a " + degreeName(degree) + " with " + std::to_string(pointCount) +
                                  " control points needs " + std::to_string(expected) +
                                  " knots, got " + std::to_string(knots.size()));
  }
  for (std::size_t j = 0; j < knots.size(); ++j) {
    if (!std::isfinite(knots[j])) {
      throw CurveError("knots/" + std::to_string(j),
                       "knot " + knotName(j) + " is not finite: " + numberText(knots[j]));
    }
    if (j > 0 && knots[j] < knots[j - 1]) {
      throw CurveError("knots/" + std::to_string(j),
                       "knot vector must be non-decreasing: " + knotName(j) + " = " +
                           numberText(knots[j]) + " < " + knotName(j - 1) + " = " +
                           numberText(knots[j - 1]));
    }
  }
  for (std::size_t j = 0; j < knots.size();) {
    std::size_t e = j;
    while (e + 1 < knots.size() && knots[e + 1] == knots[j]) ++e;
    const std::size_t multiplicity = e - j + 1;
    if (multiplicity > p + 1) {
      throw CurveError("knots/" + std::to_string(j + p + 1),
                       "knot " + numberText(knots[j]) + " has multiplicity " +
                           std::to_string(multiplicity) + " (" + knotName(j) + ".." + knotName(e) +
                           "); a " + degreeName(degree) + " allows at most " +
                           std::to_string(p + 1));
    }
    j = e + 1;
  }
  const std::size_t n = pointCount - 1;
  if (!(knots[p] < knots[n + 1])) {
    throw CurveError("knots", "the valid domain [" + knotName(p) + ", " + knotName(n + 1) +
                                  "] = [" + numberText(knots[p]) + ", " + numberText(knots[n + 1]) +
                                  "] is empty");
  }
}

// Periodic uniform knots for the wrapped point list of `count` points (count =
// user points + degree): spacing 1 / (count - degree), valid domain [0, 1].
std::vector<double> periodicKnots(std::size_t count, int degree) {
  const double segments = static_cast<double>(count - static_cast<std::size_t>(degree));
  std::vector<double> knots(count + static_cast<std::size_t>(degree) + 1);
  for (std::size_t j = 0; j < knots.size(); ++j) {
    knots[j] = (static_cast<double>(j) - degree) / segments;
  }
  return knots;
}

// Bezier points of the span [k_s, k_{s+1}] by local Boehm knot insertion: take
// the p + 1 control points P_{s-p}..P_s and their 2p knots u_1..u_2p = k_{s-p+1}..k_{s+p},
// insert a = k_s until u_1..u_p all equal a, then b = k_{s+1} until u_{p+1}..u_2p
// all equal b; the window's points are then the Bezier points of the span.
// Boehm: inserting x into [u_p, u_{p+1}] replaces Q_0..Q_p by Q_0, Q'_1..Q'_p, Q_p with
// Q'_j = (1 - a_j) Q_{j-1} + a_j Q_j, a_j = (x - u_j) / (u_{j+p} - u_j); the
// denominators are >= b - a > 0 because u_j <= a < b <= u_{j+p}.
std::vector<Vec3> spanToBezier(const std::vector<Vec3>& cps, const std::vector<double>& knots,
                               std::size_t s, std::size_t p) {
  std::vector<Vec3> q(cps.begin() + static_cast<std::ptrdiff_t>(s - p),
                      cps.begin() + static_cast<std::ptrdiff_t>(s + 1));
  // u[0] is unused so that the indices read as in the formula: u[1..2p].
  std::vector<double> u(2 * p + 1, 0.0);
  for (std::size_t j = 1; j <= 2 * p; ++j) u[j] = knots[s - p + j];
  const double a = knots[s], b = knots[s + 1];

  std::vector<Vec3> next(p + 2);
  auto insert = [&](double x) {
    next[0] = q[0];
    next[p + 1] = q[p];
    for (std::size_t j = 1; j <= p; ++j) {
      const double w = (x - u[j]) / (u[j + p] - u[j]);
      next[j] = (1.0 - w) * q[j - 1] + w * q[j];
    }
  };
  // Left end: after inserting a, the window moves one to the right (drop the first
  // point and knot); u_p = a stays in place, so repeat until u_1 == a.
  while (u[1] != a) {
    insert(a);
    std::copy(next.begin() + 1, next.end(), q.begin());
    // New knots u_1..u_p, a, u_{p+1}..u_2p, minus the first.
    std::rotate(u.begin() + 1, u.begin() + 2, u.begin() + static_cast<std::ptrdiff_t>(p) + 1);
    u[p] = a;
  }
  // Right end: the window keeps its place (drop the last point and knot).
  while (u[2 * p] != b) {
    insert(b);
    std::copy(next.begin(), next.end() - 1, q.begin());
    std::rotate(u.begin() + static_cast<std::ptrdiff_t>(p) + 1,
                u.begin() + static_cast<std::ptrdiff_t>(2 * p),
                u.begin() + static_cast<std::ptrdiff_t>(2 * p) + 1);
    u[p + 1] = b;
  }
  return q;
}

bool uniformlySpaced(const std::vector<double>& knots) {
  const double step = knots[1] - knots[0];
  if (!(step > 0.0)) return false;
  const double tol = 1e-12 * std::max(1.0, std::fabs(knots.back() - knots.front()));
  for (std::size_t j = 1; j < knots.size(); ++j) {
    if (std::fabs(knots[j] - knots[j - 1] - step) > tol) return false;
  }
  return true;
}

}  // namespace

std::vector<double> makeKnots(KnotKind kind, std::size_t pointCount, int degree) {
  requireDegree(degree);
  requireOpenPointCount(pointCount, degree);
  const std::size_t p = static_cast<std::size_t>(degree);
  const std::size_t n = pointCount - 1;
  std::vector<double> knots(n + p + 2);
  if (kind == KnotKind::Uniform) {
    // k_j = (j - p) / (n + 1 - p): k_p = 0, k_{n+1} = 1.
    const double segments = static_cast<double>(n + 1 - p);
    for (std::size_t j = 0; j < knots.size(); ++j) {
      knots[j] = (static_cast<double>(j) - degree) / segments;
    }
    return knots;
  }
  // Clamped: p + 1 zeros, n - p interior knots j / (n - p + 1), p + 1 ones.
  const double segments = static_cast<double>(n - p + 1);
  for (std::size_t j = 0; j < knots.size(); ++j) {
    if (j <= p) {
      knots[j] = 0.0;
    } else if (j > n) {
      knots[j] = 1.0;
    } else {
      knots[j] = static_cast<double>(j - p) / segments;
    }
  }
  return knots;
}

BSplineCurve::BSplineCurve(std::vector<Vec3> points, int degree, std::vector<double> knots,
                           bool closed)
    : m_points(std::move(points)), m_degree(degree), m_knots(std::move(knots)), m_closed(closed) {
  requireDegree(degree);
  requireFinitePoints(m_points);
  const std::size_t p = static_cast<std::size_t>(degree);
  if (closed) {
    if (m_points.size() < 3) {
      throw CurveError("points", "a closed B-spline needs at least 3 control points, got " +
                                     std::to_string(m_points.size()));
    }
    if (!m_knots.empty()) {
      throw CurveError("knots",
                       "a closed (periodic) B-spline generates its own uniform knots; "
                       "give no knot vector");
    }
    // Wrap the first `degree` points around (modulo, so that fewer points than the
    // degree still close): N user points give N uniform segments.
    m_deBoorPoints = m_points;
    for (std::size_t j = 0; j < p; ++j) m_deBoorPoints.push_back(m_points[j % m_points.size()]);
    m_knots = periodicKnots(m_deBoorPoints.size(), degree);
  } else {
    requireOpenPointCount(m_points.size(), degree);
    validateKnots(m_knots, m_points.size(), degree);
    m_deBoorPoints = m_points;
  }

  const std::size_t n = m_deBoorPoints.size() - 1;
  for (std::size_t s = p; s <= n; ++s) {
    if (!(m_knots[s] < m_knots[s + 1])) continue;  // empty span
    m_pieces.push_back(
        BezierPiece{m_knots[s], m_knots[s + 1], spanToBezier(m_deBoorPoints, m_knots, s, p)});
  }
  CT_CHECK(!m_pieces.empty());
}

Interval BSplineCurve::domain() const {
  const std::size_t p = static_cast<std::size_t>(m_degree);
  return {m_knots[p], m_knots[m_deBoorPoints.size()]};
}

Vec3 BSplineCurve::deBoor(double t) const {
  const std::size_t p = static_cast<std::size_t>(m_degree);
  const std::size_t n = m_deBoorPoints.size() - 1;
  const Interval dom = domain();
  t = std::clamp(t, dom.lo, dom.hi);
  // Span s with k_s <= t < k_{s+1}, p <= s <= n; at the right end the last non-empty span.
  std::size_t s = static_cast<std::size_t>(std::upper_bound(m_knots.begin(), m_knots.end(), t) -
                                           m_knots.begin());
  s = std::clamp<std::size_t>(s == 0 ? 0 : s - 1, p, n);
  while (s > p && !(m_knots[s] < m_knots[s + 1])) --s;

  // d_j = P_{s-p+j}; level r: d_j = (1 - a) d_{j-1} + a d_j,
  // a = (t - k_{s-p+j}) / (k_{s+1+j-r} - k_{s-p+j}) for j = p down to r.
  Vec3 d[kMaxDegree + 1];
  for (std::size_t j = 0; j <= p; ++j) d[j] = m_deBoorPoints[s - p + j];
  for (std::size_t r = 1; r <= p; ++r) {
    for (std::size_t j = p; j >= r; --j) {
      const double lo = m_knots[s - p + j];
      const double hi = m_knots[s + 1 + j - r];
      const double a = (t - lo) / (hi - lo);
      d[j] = (1.0 - a) * d[j - 1] + a * d[j];
    }
  }
  return d[p];
}

CurveDerivs BSplineCurve::evaluate(double t, Side side) const {
  const Interval dom = domain();
  t = std::clamp(t, dom.lo, dom.hi);
  // First piece with t <= t1 (Left) or t < t1 (Right); the last one at the end.
  auto it = side == Side::Left
                ? std::lower_bound(m_pieces.begin(), m_pieces.end(), t,
                                   [](const BezierPiece& b, double x) { return b.t1 < x; })
                : std::upper_bound(m_pieces.begin(), m_pieces.end(), t,
                                   [](double x, const BezierPiece& b) { return x < b.t1; });
  if (it == m_pieces.end()) --it;
  const BezierPiece& piece = *it;
  const double h = piece.t1 - piece.t0;
  CurveDerivs local = evaluateBezier(piece.points, (t - piece.t0) / h);
  // Chain rule: d/dt = (1/h) d/du.
  local.d1 /= h;
  local.d2 /= h * h;
  local.d3 /= h * h * h;
  return local;
}

std::vector<double> BSplineCurve::joints() const {
  std::vector<double> result;
  for (std::size_t k = 1; k < m_pieces.size(); ++k) result.push_back(m_pieces[k].t0);
  return result;
}

std::vector<BezierPiece> BSplineCurve::bezierPieces() const { return m_pieces; }

std::optional<NativeForm> BSplineCurve::nativeForm() const {
  if (m_degree != 3 || !uniformlySpaced(m_knots)) return std::nullopt;
  // Uniform knots: span s = 3 + i uses P_i..P_{i+3} over [k_{3+i}, k_{4+i}].
  NativeForm native;
  native.basis = NativeForm::Basis::BSpline;
  native.points = m_deBoorPoints;
  const std::size_t n = m_deBoorPoints.size() - 1;
  native.segmentParams.assign(m_knots.begin() + 3,
                              m_knots.begin() + static_cast<std::ptrdiff_t>(n) + 2);
  return native;
}

std::vector<double> BSplineCurve::controlParams() const {
  // Greville abscissae xi_i = (k_{i+1} + ... + k_{i+p}) / p. For a closed curve
  // those of the first N wrapped points (ascending; the first ones may lie below
  // 0, the parameter being periodic with period 1).
  const std::size_t p = static_cast<std::size_t>(m_degree);
  std::vector<double> xi(m_points.size());
  for (std::size_t i = 0; i < xi.size(); ++i) {
    double sum = 0.0;
    for (std::size_t j = 1; j <= p; ++j) sum += m_knots[i + j];
    xi[i] = sum / static_cast<double>(p);
  }
  return xi;
}

std::unique_ptr<Curve> BSplineCurve::transformed(const Affine& a) const {
  std::vector<Vec3> points = m_points;
  for (Vec3& q : points) q = a.applyPoint(q);
  return std::make_unique<BSplineCurve>(std::move(points), m_degree,
                                        m_closed ? std::vector<double>{} : m_knots, m_closed);
}

std::unique_ptr<Curve> BSplineCurve::clone() const { return std::make_unique<BSplineCurve>(*this); }

}  // namespace ct
