#include "curves/analysis.h"

#include "curves/bezier.h"
#include "curves/check.h"

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace ct {

namespace {

/// Nodes and weights of n-point Gauss-Legendre quadrature on [-1, 1], found once by
/// Newton's method on P_n with the three-term recurrence
/// (k+1) P_{k+1}(x) = (2k+1) x P_k(x) - k P_{k-1}(x) and P_n'(x) = n (x P_n - P_{n-1}) / (x^2 - 1);
/// the weights are 2 / ((1 - x^2) P_n'(x)^2).
struct GaussLegendre {
  static constexpr int kN = 12;  // exact for polynomials of degree 23
  std::array<double, kN> x{};
  std::array<double, kN> w{};

  GaussLegendre() {
    for (int i = 0; i < kN; ++i) {
      // Chebyshev-like initial guess for the i-th root (descending order).
      double r = std::cos(glm::pi<double>() * (i + 0.75) / (kN + 0.5));
      double dp = 1.0;
      for (int iter = 0; iter < 100; ++iter) {
        double p0 = 1.0;
        double p1 = r;
        for (int k = 1; k < kN; ++k) {
          const double p2 = ((2.0 * k + 1.0) * r * p1 - k * p0) / (k + 1.0);
          p0 = p1;
          p1 = p2;
        }
        dp = kN * (r * p1 - p0) / (r * r - 1.0);
        const double step = p1 / dp;
        r -= step;
        if (std::abs(step) < 1e-16) break;
      }
      x[static_cast<std::size_t>(i)] = r;
      w[static_cast<std::size_t>(i)] = 2.0 / ((1.0 - r * r) * dp * dp);
    }
  }
};

const GaussLegendre& gaussLegendre() {
  static const GaussLegendre rule;
  return rule;
}

double speed(const Curve& c, double t) { return glm::length(c.evaluate(t).d1); }

/// Gauss-Legendre estimate of the integral of the speed over [a, b].
double gaussSpeed(const Curve& c, double a, double b) {
  const GaussLegendre& g = gaussLegendre();
  const double half = 0.5 * (b - a);
  const double mid = 0.5 * (a + b);
  double sum = 0.0;
  for (int i = 0; i < GaussLegendre::kN; ++i) {
    sum += g.w[static_cast<std::size_t>(i)] * speed(c, mid + half * g.x[static_cast<std::size_t>(i)]);
  }
  return sum * half;
}

/// Adaptive bisection: accept the two-half estimate when it agrees with the whole-interval
/// one to within tol (the halves are far more accurate than that difference suggests).
double adaptiveSpeed(const Curve& c, double a, double b, double whole, double tol, int depth) {
  const double m = 0.5 * (a + b);
  const double left = gaussSpeed(c, a, m);
  const double right = gaussSpeed(c, m, b);
  const double halves = left + right;
  if (std::abs(halves - whole) <= tol || depth >= 40 || !(m > a && m < b)) return halves;
  return adaptiveSpeed(c, a, m, left, 0.5 * tol, depth + 1) +
         adaptiveSpeed(c, m, b, right, 0.5 * tol, depth + 1);
}

/// [a, b] cut at the curve's joints strictly inside it.
std::vector<double> breakpoints(const Curve& c, double a, double b) {
  std::vector<double> cuts{a};
  for (double j : c.joints()) {
    if (j > a && j < b) cuts.push_back(j);
  }
  cuts.push_back(b);
  return cuts;
}

Aabb hullBoundsRefined(const std::vector<Vec3>& points, int levels) {
  if (levels == 0 || points.size() <= 2) return bezierHullBounds(points);
  auto [left, right] = subdivideBezier(points, 0.5);
  Aabb box = hullBoundsRefined(left, levels - 1);
  box.extend(hullBoundsRefined(right, levels - 1));
  return box;
}

/// One coordinate of a Bezier of degree <= 3 at u, by de Casteljau.
double bezierCoord(const std::vector<Vec3>& b, int axis, double u) {
  double c[4];
  const std::size_t n = b.size();
  for (std::size_t i = 0; i < n; ++i) c[i] = b[i][axis];
  for (std::size_t level = 1; level < n; ++level) {
    for (std::size_t i = 0; i + level < n; ++i) c[i] = (1 - u) * c[i] + u * c[i + 1];
  }
  return c[0];
}

/// Exact box of a piece of degree <= 3: per axis the end values and the values where
/// the hodograph's coordinate vanishes. Up to the factor n that coordinate is the
/// Bernstein polynomial with coefficients d_i = b_{i+1} - b_i; in powers of u, for a
/// cubic (d0 - 2 d1 + d2) u^2 + 2 (d1 - d0) u + d0, for a quadratic (d1 - d0) u + d0.
Aabb lowDegreeBounds(const std::vector<Vec3>& b) {
  Aabb box;
  box.extend(b.front());
  box.extend(b.back());
  if (b.size() <= 2) return box;
  for (int axis = 0; axis < 3; ++axis) {
    const double d0 = b[1][axis] - b[0][axis];
    const double d1 = b[2][axis] - b[1][axis];
    double qa = 0.0, qb = d1 - d0, qc = d0;  // quadratic: hodograph ~ d0 (1-u) + d1 u
    if (b.size() == 4) {
      const double d2 = b[3][axis] - b[2][axis];
      qa = d0 - 2 * d1 + d2;
      qb = 2 * (d1 - d0);
    }
    double roots[2];
    int count = 0;
    const double scale = std::abs(qa) + std::abs(qb) + std::abs(qc);
    if (std::abs(qa) <= 1e-14 * scale) {
      if (qb != 0.0) roots[count++] = -qc / qb;
    } else {
      const double disc = qb * qb - 4 * qa * qc;
      if (disc >= 0.0) {
        // The numerically stable pair of quadratic roots.
        const double q = -0.5 * (qb + std::copysign(std::sqrt(disc), qb));
        roots[count++] = q / qa;
        if (q != 0.0) roots[count++] = qc / q;
      }
    }
    for (int r = 0; r < count; ++r) {
      if (roots[r] > 0.0 && roots[r] < 1.0) {
        const double v = bezierCoord(b, axis, roots[r]);
        box.lo[axis] = std::min(box.lo[axis], v);
        box.hi[axis] = std::max(box.hi[axis], v);
      }
    }
  }
  return box;
}

}  // namespace

double curvature(const Curve& c, double t) {
  const CurveDerivs d = c.evaluate(t);
  const double s = glm::length(d.d1);
  const double s3 = s * s * s;
  if (!(s3 > 0.0)) return 0.0;  // speed vanishes (or underflows): no defined curvature
  const double k = glm::length(glm::cross(d.d1, d.d2)) / s3;
  return std::isfinite(k) ? k : 0.0;
}

double arcLength(const Curve& c, double a, double b, double relTol) {
  if (a == b) return 0.0;
  if (a > b) return -arcLength(c, b, a, relTol);
  const Interval dom = c.domain();
  a = std::clamp(a, dom.lo, dom.hi);
  b = std::clamp(b, dom.lo, dom.hi);
  const std::vector<double> cuts = breakpoints(c, a, b);

  // A first estimate per span sets the absolute tolerance; spans then share it in
  // proportion to their parameter length.
  std::vector<double> coarse(cuts.size() - 1);
  double total = 0.0;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    coarse[i] = gaussSpeed(c, cuts[i], cuts[i + 1]);
    total += coarse[i];
  }
  if (!(total > 0.0)) return 0.0;
  const double absTol = std::max(relTol, 1e-15) * total;
  double length = 0.0;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double share = (cuts[i + 1] - cuts[i]) / (b - a);
    length += adaptiveSpeed(c, cuts[i], cuts[i + 1], coarse[i], absTol * share, 0);
  }
  return length;
}

double arcLength(const Curve& c) { return arcLength(c, c.domain().lo, c.domain().hi); }

Aabb curveBounds(const Curve& c) {
  Aabb box;
  const std::vector<BezierPiece> pieces = c.bezierPieces();
  if (!pieces.empty()) {
    // Degree <= 3: exact extrema. Higher degrees: two halvings shrink the hull towards the
    // curve (its excess is O(h^2) in the piece length) while still containing it.
    for (const BezierPiece& piece : pieces) {
      box.extend(piece.degree() <= 3 ? lowDegreeBounds(piece.points)
                                     : hullBoundsRefined(piece.points, 2));
    }
    // A few ulps of slack so that rounded evaluations near an extremum stay inside.
    const Vec3 m = glm::max(glm::abs(box.lo), glm::abs(box.hi));
    const Vec3 slack = 8.0 * std::numeric_limits<double>::epsilon() * m;
    box.lo -= slack;
    box.hi += slack;
    return box;
  }
  // Not polynomial: sample densely; between samples t_i, t_i + h the curve deviates from
  // the chord by at most h^2 / 8 max|p''| per coordinate, so widen by that (with the
  // sampled max|p''| and a safety factor of 2 for the unsampled peaks).
  const Interval dom = c.domain();
  const std::vector<double> cuts = breakpoints(c, dom.lo, dom.hi);
  constexpr int kSamples = 512;  // per span
  double widen = 0.0;
  for (std::size_t s = 0; s + 1 < cuts.size(); ++s) {
    const double h = (cuts[s + 1] - cuts[s]) / kSamples;
    double maxAcc = 0.0;
    for (int i = 0; i <= kSamples; ++i) {
      const double t = i == kSamples ? cuts[s + 1] : cuts[s] + h * i;
      const CurveDerivs d = c.evaluate(t, i == kSamples ? Side::Left : Side::Right);
      box.extend(d.p);
      maxAcc = std::max(maxAcc, glm::length(d.d2));
    }
    widen = std::max(widen, 2.0 * h * h / 8.0 * maxAcc);
  }
  box.lo -= Vec3(widen);
  box.hi += Vec3(widen);
  return box;
}

std::vector<JointContinuity> analyzeContinuity(const Curve& c, double tol) {
  const Interval dom = c.domain();
  const double diag = std::max(glm::length(curveBounds(c).diagonal()), 1e-300);
  const double len = std::max(dom.length(), 1e-300);

  // Floor of the magnitude that tol is relative to, for the m-th derivative: the size a
  // derivative of order m has on this curve's scale (diag / len^m). It keeps two
  // derivatives that are both zero up to rounding from being called different.
  std::array<double, 4> floorMag{};
  for (int m = 0; m < 4; ++m) floorMag[static_cast<std::size_t>(m)] = diag / std::pow(len, m);

  auto classify = [&](double t, const CurveDerivs& l, const CurveDerivs& r) {
    const std::array<Vec3, 4> a{l.p, l.d1, l.d2, l.d3};
    const std::array<Vec3, 4> b{r.p, r.d1, r.d2, r.d3};
    auto scale = [&](std::size_t m) {
      return std::max({glm::length(a[m]), glm::length(b[m]), floorMag[m]});
    };
    auto equal = [&](std::size_t m) { return glm::length(a[m] - b[m]) <= tol * scale(m); };
    // Parallel with positive ratio: same unit direction (both must be clearly non-zero).
    auto parallel = [&](std::size_t m) {
      const double la = glm::length(a[m]);
      const double lb = glm::length(b[m]);
      const double zero = tol * floorMag[m];
      if (la <= zero || lb <= zero) return false;
      return glm::length(a[m] / la - b[m] / lb) <= tol;
    };
    JointContinuity jc;
    jc.t = t;
    int k = -1;
    while (k < 3 && equal(static_cast<std::size_t>(k + 1))) ++k;
    jc.c = k;
    // G^k = C^(k-1) plus parallel k-th derivatives; G^0 is C^0.
    jc.g = k;
    if (k >= 0 && k < 3 && parallel(static_cast<std::size_t>(k + 1))) jc.g = k + 1;
    return jc;
  };

  std::vector<JointContinuity> result;
  for (double t : c.joints()) {
    if (!(t > dom.lo && t < dom.hi)) continue;
    result.push_back(classify(t, c.evaluate(t, Side::Left), c.evaluate(t, Side::Right)));
  }
  // The closing joint: the end meets the start.
  const CurveDerivs end = c.evaluate(dom.hi, Side::Left);
  const CurveDerivs start = c.evaluate(dom.lo, Side::Right);
  const double posScale = std::max({glm::length(end.p), glm::length(start.p), diag});
  if (glm::length(end.p - start.p) <= tol * posScale) {
    result.push_back(classify(dom.hi, end, start));
  }
  return result;
}

}  // namespace ct
