#pragma once
// Distribution functions for the noise-aware test: normal, Student t and binomial
// tails through the regularized incomplete beta function.

#include <cstdint>

namespace ct {

/// Regularized incomplete beta I_x(a, b), a, b > 0, 0 <= x <= 1.
double regularizedIncompleteBeta(double a, double b, double x);

/// Two-sided p-value of a standard normal statistic: P(|Z| >= |z|).
double normalTwoSidedP(double z);

/// Two-sided p-value of a Student t statistic with `dof` degrees of freedom: P(|T| >= |t|).
double studentTwoSidedP(double t, double dof);

/// Upper binomial tail P(K >= k) for K ~ Binomial(n, p).
double binomialUpperTail(std::int64_t n, std::int64_t k, double p);

}  // namespace ct
