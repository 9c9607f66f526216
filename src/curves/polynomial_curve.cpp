#include "curves/polynomial_curve.h"

#include "curves/check.h"

#include <algorithm>
#include <cmath>

namespace ct {

PolynomialCurve::PolynomialCurve(std::vector<Vec3> coefficients, Interval domain)
    : m_coefficients(std::move(coefficients)), m_domain(domain) {
  if (m_coefficients.empty())
    throw CurveError("coefficients", "a polynomial curve needs at least one coefficient");
  for (std::size_t k = 0; k < m_coefficients.size(); ++k) {
    const Vec3& c = m_coefficients[k];
    if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z))
      throw CurveError("coefficients", "the coefficient of t^" + std::to_string(k) +
                                           " has a non-finite entry");
  }
  if (!std::isfinite(m_domain.lo) || !std::isfinite(m_domain.hi) || !(m_domain.lo < m_domain.hi))
    throw CurveError("domain", "a polynomial curve needs a finite domain with lo < hi");
}

CurveDerivs PolynomialCurve::evaluate(double t, Side) const {
  t = std::clamp(t, m_domain.lo, m_domain.hi);
  // Horner's scheme carried along for the first three Taylor coefficients:
  // after the loop r.dk holds p^(k)(t) / k!.
  CurveDerivs r;
  for (auto it = m_coefficients.rbegin(); it != m_coefficients.rend(); ++it) {
    r.d3 = r.d3 * t + r.d2;
    r.d2 = r.d2 * t + r.d1;
    r.d1 = r.d1 * t + r.p;
    r.p = r.p * t + *it;
  }
  r.d2 *= 2.0;
  r.d3 *= 6.0;
  return r;
}

std::vector<BezierPiece> PolynomialCurve::bezierPieces() const {
  const int n = degree();
  const double a = m_domain.lo;
  const double h = m_domain.length();
  // Binomial coefficients C(k, j) for k <= n (Pascal's triangle).
  std::vector<std::vector<double>> binom(n + 1);
  for (int k = 0; k <= n; ++k) {
    binom[k].assign(k + 1, 1.0);
    for (int j = 1; j < k; ++j) binom[k][j] = binom[k - 1][j - 1] + binom[k - 1][j];
  }
  // Substitute t = a + h u: q_j = h^j sum_{k >= j} C(k, j) a^(k-j) c_k.
  std::vector<Vec3> q(n + 1, Vec3(0.0));
  for (int j = 0; j <= n; ++j) {
    Vec3 s(0.0);
    double apow = 1.0;
    for (int k = j; k <= n; ++k) {
      s += binom[k][j] * apow * m_coefficients[k];
      apow *= a;
    }
    q[j] = std::pow(h, j) * s;
  }
  // Monomial -> Bernstein: u^j = sum_{i >= j} (C(i, j) / C(n, j)) B_i^n(u), so
  // b_i = sum_{j <= i} C(i, j) / C(n, j) q_j.
  BezierPiece piece;
  piece.t0 = m_domain.lo;
  piece.t1 = m_domain.hi;
  piece.points.assign(n + 1, Vec3(0.0));
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= i; ++j) piece.points[i] += (binom[i][j] / binom[n][j]) * q[j];
  return {piece};
}

std::vector<Vec3> PolynomialCurve::controlPoints() const { return bezierPieces().front().points; }

std::vector<double> PolynomialCurve::controlParams() const {
  // Greville abscissae of a single Bezier piece: lo + (i / n) (hi - lo).
  const int n = degree();
  if (n == 0) return {m_domain.lo};
  std::vector<double> out(n + 1);
  for (int i = 0; i <= n; ++i) out[i] = m_domain.lo + m_domain.length() * i / n;
  out[n] = m_domain.hi;
  return out;
}

std::unique_ptr<Curve> PolynomialCurve::transformed(const Affine& a) const {
  // A (sum_k c_k t^k) + d: the constant term is a point, the others are vectors.
  std::vector<Vec3> c = m_coefficients;
  c[0] = a.applyPoint(c[0]);
  for (std::size_t k = 1; k < c.size(); ++k) c[k] = a.applyVector(c[k]);
  return std::make_unique<PolynomialCurve>(std::move(c), m_domain);
}

std::unique_ptr<Curve> PolynomialCurve::clone() const {
  return std::make_unique<PolynomialCurve>(*this);
}

}  // namespace ct
