// Distribution tails; see stat_math.h.
#include "image/stat_math.h"

#include "curves/check.h"

#include <cmath>
#include <limits>

namespace ct {

namespace {

/// Continued fraction of I_x(a,b) (modified Lentz), valid for x < (a+1)/(a+b+2):
/// I_x(a,b) = x^a (1-x)^b / (a B(a,b)) * 1 / (1 + d1 / (1 + d2 / (1 + ...))) with
/// d_{2m+1} = -(a+m)(a+b+m) x / ((a+2m)(a+2m+1)), d_{2m} = m (b-m) x / ((a+2m-1)(a+2m)).
double betaContinuedFraction(double a, double b, double x) {
  constexpr double tiny = 1e-300;
  constexpr double eps = 1e-15;
  double c = 1.0;
  double d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < tiny) d = tiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 100000; ++m) {
    const double m2 = 2.0 * m;
    double num = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
    d = 1.0 + num * d;
    if (std::abs(d) < tiny) d = tiny;
    c = 1.0 + num / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    h *= d * c;
    num = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
    d = 1.0 + num * d;
    if (std::abs(d) < tiny) d = tiny;
    c = 1.0 + num / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < eps) break;
  }
  return h;
}

}  // namespace

double regularizedIncompleteBeta(double a, double b, double x) {
  CT_CHECK(a > 0.0 && b > 0.0);
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double logFront =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  // The fraction converges fast on one side of the mean; use I_x(a,b) = 1 - I_{1-x}(b,a) on the
  // other.
  if (x < (a + 1.0) / (a + b + 2.0)) return std::exp(logFront) * betaContinuedFraction(a, b, x) / a;
  return 1.0 - std::exp(logFront) * betaContinuedFraction(b, a, 1.0 - x) / b;
}

double normalTwoSidedP(double z) {
  if (std::isnan(z)) return 1.0;
  return std::erfc(std::abs(z) / std::sqrt(2.0));
}

double studentTwoSidedP(double t, double dof) {
  if (std::isnan(t)) return 1.0;
  if (std::isinf(t)) return 0.0;
  if (!(dof > 0.0) || std::isinf(dof) || dof > 1e7) return normalTwoSidedP(t);
  // P(|T| >= t) = I_{dof/(dof+t^2)}(dof/2, 1/2).
  return regularizedIncompleteBeta(0.5 * dof, 0.5, dof / (dof + t * t));
}

double binomialUpperTail(std::int64_t n, std::int64_t k, double p) {
  CT_CHECK(n >= 0 && p >= 0.0 && p <= 1.0);
  if (k <= 0) return 1.0;
  if (k > n) return 0.0;
  // P(K >= k) = I_p(k, n - k + 1).
  return regularizedIncompleteBeta(static_cast<double>(k), static_cast<double>(n - k + 1), p);
}

}  // namespace ct
