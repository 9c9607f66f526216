// stat_math: incomplete beta, normal/t/binomial tails against closed forms, tables
// and direct summation.
#include "image/stat_math.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

/// P(K >= k) by summing the binomial pmf in log space (a second algorithm).
double binomialTailBySum(std::int64_t n, std::int64_t k, double p) {
  double s = 0.0;
  for (std::int64_t j = k; j <= n; ++j) {
    const double logPmf = std::lgamma(n + 1.0) - std::lgamma(j + 1.0) - std::lgamma(n - j + 1.0) +
                          j * std::log(p) + (n - j) * std::log1p(-p);
    s += std::exp(logPmf);
  }
  return s;
}

}  // namespace

TEST(StatMath, IncompleteBetaMatchesClosedForms) {
  for (double x : {0.01, 0.2, 0.5, 0.77, 0.99}) {
    EXPECT_NEAR(ct::regularizedIncompleteBeta(1.0, 1.0, x), x, 1e-12);
    EXPECT_NEAR(ct::regularizedIncompleteBeta(3.5, 1.0, x), std::pow(x, 3.5), 1e-12);
    EXPECT_NEAR(ct::regularizedIncompleteBeta(1.0, 4.0, x), 1.0 - std::pow(1.0 - x, 4.0), 1e-12);
    EXPECT_NEAR(ct::regularizedIncompleteBeta(2.0, 2.0, x), 3 * x * x - 2 * x * x * x, 1e-12);
    // I_x(1/2, 1/2) = (2/pi) asin(sqrt x).
    EXPECT_NEAR(ct::regularizedIncompleteBeta(0.5, 0.5, x),
                2.0 / std::numbers::pi * std::asin(std::sqrt(x)), 1e-10);
  }
  EXPECT_EQ(ct::regularizedIncompleteBeta(2.0, 3.0, 0.0), 0.0);
  EXPECT_EQ(ct::regularizedIncompleteBeta(2.0, 3.0, 1.0), 1.0);
}

TEST(StatMath, NormalTailMatchesTable) {
  EXPECT_NEAR(ct::normalTwoSidedP(1.959964), 0.05, 1e-6);
  EXPECT_NEAR(ct::normalTwoSidedP(-2.575829), 0.01, 1e-6);
  EXPECT_NEAR(ct::normalTwoSidedP(0.0), 1.0, 1e-15);
  EXPECT_NEAR(ct::normalTwoSidedP(1.0), 0.3173105, 1e-6);
}

TEST(StatMath, StudentTailMatchesTablesAndCauchy) {
  // Two-sided 5% critical values of Student's t (printed tables).
  EXPECT_NEAR(ct::studentTwoSidedP(12.706, 1.0), 0.05, 1e-4);
  EXPECT_NEAR(ct::studentTwoSidedP(2.228, 10.0), 0.05, 1e-4);
  EXPECT_NEAR(ct::studentTwoSidedP(2.042, 30.0), 0.05, 1e-4);
  EXPECT_NEAR(ct::studentTwoSidedP(3.169, 10.0), 0.01, 1e-4);
  // dof = 1 is the Cauchy distribution: P(|T| >= t) = 1 - (2/pi) atan(t).
  for (double t : {0.3, 1.0, 4.0, 50.0})
    EXPECT_NEAR(ct::studentTwoSidedP(t, 1.0), 1.0 - 2.0 / std::numbers::pi * std::atan(t), 1e-10);
  // Large dof approaches the normal.
  EXPECT_NEAR(ct::studentTwoSidedP(1.959964, 1e6), 0.05, 1e-5);
  EXPECT_EQ(ct::studentTwoSidedP(INFINITY, 5.0), 0.0);
}

TEST(StatMath, BinomialTailMatchesDirectSum) {
  for (std::int64_t n : {1, 7, 50, 400}) {
    for (double p : {0.01, 0.05, 0.3, 0.9}) {
      for (std::int64_t k = 0; k <= n; k += std::max<std::int64_t>(1, n / 9)) {
        const double expected = k == 0 ? 1.0 : binomialTailBySum(n, k, p);
        EXPECT_NEAR(ct::binomialUpperTail(n, k, p), expected, 1e-10 + 1e-8 * expected)
            << n << " " << k << " " << p;
      }
    }
  }
  // Large n, deep tail: relative agreement.
  const double expected = binomialTailBySum(20000, 1150, 0.05);
  EXPECT_NEAR(ct::binomialUpperTail(20000, 1150, 0.05) / expected, 1.0, 1e-8);
  EXPECT_EQ(ct::binomialUpperTail(10, 11, 0.5), 0.0);
}
