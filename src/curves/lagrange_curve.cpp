#include "curves/lagrange_curve.h"

#include "curves/check.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numeric>

namespace ct {

namespace {

/// Shortest round-trip decimal form of a double, for error messages.
std::string formatNumber(double x) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

bool isFinite(const Vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

/// out_j = sum_{i != j} (w_i / w_j) (v_i - v_j) / (t_j - t_i): the barycentric
/// differentiation matrix (diagonal = minus the off-diagonal row sum) applied
/// to the node values v of a polynomial of degree <= n, giving its derivative
/// at the nodes exactly (up to rounding).
std::vector<Vec3> differentiateAtNodes(const std::vector<double>& t, const std::vector<double>& w,
                                       const std::vector<Vec3>& v) {
  const std::size_t n1 = t.size();
  std::vector<Vec3> out(n1, Vec3(0.0));
  for (std::size_t j = 0; j < n1; ++j) {
    Vec3 s(0.0);
    for (std::size_t i = 0; i < n1; ++i)
      if (i != j) s += (w[i] / w[j]) * (v[i] - v[j]) / (t[j] - t[i]);
    out[j] = s;
  }
  return out;
}

}  // namespace

LagrangeCurve::LagrangeCurve(std::vector<Vec3> points, std::vector<double> params)
    : m_points(std::move(points)), m_params(std::move(params)) {
  const std::size_t n1 = m_points.size();
  if (n1 < 2)
    throw CurveError("points", "a Lagrange curve needs at least 2 points, got " + std::to_string(n1));
  if (m_params.size() != n1)
    throw CurveError("params", "a Lagrange curve through " + std::to_string(n1) + " points needs " +
                                   std::to_string(n1) + " params, got " +
                                   std::to_string(m_params.size()));
  for (std::size_t i = 0; i < n1; ++i) {
    if (!isFinite(m_points[i]))
      throw CurveError("points/" + std::to_string(i),
                       "point " + std::to_string(i) + " has a non-finite coordinate");
    if (!std::isfinite(m_params[i]))
      throw CurveError("params/" + std::to_string(i),
                       "Lagrange parameter t_" + std::to_string(i) + " is not finite");
  }
  // Equal parameters make the Vandermonde matrix A singular; report the first
  // pair in index order.
  std::vector<std::size_t> order(n1);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return m_params[a] < m_params[b]; });
  std::size_t bestI = n1, bestJ = n1;
  for (std::size_t k = 0; k + 1 < n1; ++k) {
    const std::size_t a = order[k];
    for (std::size_t l = k + 1; l < n1 && m_params[order[l]] == m_params[a]; ++l) {
      const std::size_t lo = std::min(a, order[l]), hi = std::max(a, order[l]);
      if (lo < bestI || (lo == bestI && hi < bestJ)) {
        bestI = lo;
        bestJ = hi;
      }
    }
  }
  if (bestI < n1)
    throw CurveError("params", "Lagrange parameters t_" + std::to_string(bestI) + " and t_" +
                                   std::to_string(bestJ) + " are equal (" +
                                   formatNumber(m_params[bestI]) +
                                   "); parameters must be distinct");

  // Barycentric weights w_i = 1 / prod_{j != i} (t_i - t_j). The formulas only
  // use ratios of weights, so the factors are scaled by 4 / L (L the domain
  // length, 4/L the inverse capacity of the interval) to avoid overflow, and the
  // result is normalised to max |w_i| = 1.
  const Interval dom = domain();
  const double scale = 4.0 / dom.length();
  m_weights.assign(n1, 1.0);
  double maxW = 0.0;
  for (std::size_t i = 0; i < n1; ++i) {
    double prod = 1.0;
    for (std::size_t j = 0; j < n1; ++j)
      if (j != i) prod *= (m_params[i] - m_params[j]) * scale;
    m_weights[i] = 1.0 / prod;
    maxW = std::max(maxW, std::abs(m_weights[i]));
  }
  for (double& w : m_weights) w /= maxW;

  m_d1 = differentiateAtNodes(m_params, m_weights, m_points);
  m_d2 = differentiateAtNodes(m_params, m_weights, m_d1);
  m_d3 = differentiateAtNodes(m_params, m_weights, m_d2);
}

Interval LagrangeCurve::domain() const {
  const auto [lo, hi] = std::minmax_element(m_params.begin(), m_params.end());
  return {*lo, *hi};
}

CurveDerivs LagrangeCurve::evaluate(double t, Side) const {
  const Interval dom = domain();
  t = std::clamp(t, dom.lo, dom.hi);
  const std::size_t n1 = m_points.size();
  // Second (true) barycentric form p(t) = sum l_i p_i / sum l_i with
  // l_i = w_i / (t - t_i). p', p'', p''' are polynomials of degree < n, so the
  // same formula applied to their node values reproduces them exactly; this
  // stays accurate at and near the nodes, unlike differentiating the quotient.
  for (std::size_t i = 0; i < n1; ++i)
    if (t == m_params[i]) return {m_points[i], m_d1[i], m_d2[i], m_d3[i]};
  CurveDerivs r;
  double denom = 0.0;
  for (std::size_t i = 0; i < n1; ++i) {
    const double l = m_weights[i] / (t - m_params[i]);
    if (!std::isfinite(l)) return {m_points[i], m_d1[i], m_d2[i], m_d3[i]};  // t - t_i underflowed
    denom += l;
    r.p += l * m_points[i];
    r.d1 += l * m_d1[i];
    r.d2 += l * m_d2[i];
    r.d3 += l * m_d3[i];
  }
  const double inv = 1.0 / denom;
  r.p *= inv;
  r.d1 *= inv;
  r.d2 *= inv;
  r.d3 *= inv;
  return r;
}

std::vector<BezierPiece> LagrangeCurve::bezierPieces() const {
  // The Bezier points are the blossom values b_i = P(a^(n-i), b^i) over the
  // domain [a, b]. In the normalised variable s = (t - a) / L the Lagrange basis
  // polynomial is L_j(s) = w_j prod_{m != j} (s - s_m), a product of linear
  // factors, whose blossom at (0^(n-i), 1^i) is the average over the C(n, i)
  // ways of choosing i factors to receive 1: the z^i coefficient of
  // prod_{m != j} (-s_m + z (1 - s_m)) divided by C(n, i).
  const Interval dom = domain();
  const std::size_t n1 = m_points.size();
  const std::size_t n = n1 - 1;
  std::vector<double> s(n1);
  for (std::size_t m = 0; m < n1; ++m) s[m] = (m_params[m] - dom.lo) / dom.length();
  s[std::distance(m_params.begin(), std::min_element(m_params.begin(), m_params.end()))] = 0.0;
  s[std::distance(m_params.begin(), std::max_element(m_params.begin(), m_params.end()))] = 1.0;

  std::vector<double> binom(n1, 1.0);  // C(n, i)
  for (std::size_t i = 1; i <= n; ++i)
    binom[i] = binom[i - 1] * static_cast<double>(n - i + 1) / static_cast<double>(i);

  BezierPiece piece;
  piece.t0 = dom.lo;
  piece.t1 = dom.hi;
  piece.points.assign(n1, Vec3(0.0));
  std::vector<double> poly;
  for (std::size_t j = 0; j < n1; ++j) {
    poly.assign(1, 1.0);
    double w = 1.0;
    for (std::size_t m = 0; m < n1; ++m) {
      if (m == j) continue;
      w *= s[j] - s[m];
      // poly *= (-s_m + z (1 - s_m))
      poly.push_back(0.0);
      for (std::size_t k = poly.size() - 1; k > 0; --k)
        poly[k] = poly[k] * (-s[m]) + poly[k - 1] * (1.0 - s[m]);
      poly[0] *= -s[m];
    }
    for (std::size_t i = 0; i <= n; ++i) piece.points[i] += (poly[i] / (w * binom[i])) * m_points[j];
  }
  return {piece};
}

std::unique_ptr<Curve> LagrangeCurve::transformed(const Affine& a) const {
  // Lagrange blending functions sum to one, so mapping the points is exact.
  std::vector<Vec3> pts = m_points;
  for (Vec3& p : pts) p = a.applyPoint(p);
  return std::make_unique<LagrangeCurve>(std::move(pts), m_params);
}

std::unique_ptr<Curve> LagrangeCurve::clone() const { return std::make_unique<LagrangeCurve>(*this); }

}  // namespace ct
