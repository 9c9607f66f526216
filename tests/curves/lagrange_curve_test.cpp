#include "curve_test_support.h"
#include "curves/lagrange_curve.h"

#include "curves/basis_matrices.h"
#include "curves/bezier.h"
#include "curves/check.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace ct {
namespace {

std::vector<Vec3> randomPoints(std::mt19937& rng, std::size_t count) {
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  std::vector<Vec3> out(count);
  for (Vec3& p : out) p = Vec3(d(rng), d(rng), d(rng));
  return out;
}

/// Distinct random parameters in [lo, hi], in random order, at least 0.3 (hi - lo) / count apart.
std::vector<double> randomParams(std::mt19937& rng, std::size_t count, double lo, double hi) {
  std::uniform_real_distribution<double> d(0.0, 1.0);
  std::vector<double> t;
  while (t.size() < count) {
    const double x = lo + (hi - lo) * d(rng);
    bool ok = true;
    for (double y : t) ok = ok && std::abs(x - y) > 0.3 * (hi - lo) / static_cast<double>(count);
    if (ok) t.push_back(x);
  }
  return t;
}

/// The lecture's C = P A^-1, i.e. C A = P with A_{k,i} = t_i^k: solved densely
/// (Gaussian elimination with partial pivoting in long double) for the monomial
/// coefficients c_k, one column of C per power.
std::vector<Vec3> vandermondeSolve(const std::vector<Vec3>& p, const std::vector<double>& t) {
  const std::size_t n1 = t.size();
  const std::size_t w = n1 + 3;  // row width: n1 unknowns + 3 right-hand sides
  // Row i of the system: sum_k c_k t_i^k = p_i (the transpose of C A = P).
  std::vector<long double> m(n1 * w);
  const auto at = [&](std::size_t r, std::size_t c) -> long double& { return m[r * w + c]; };
  for (std::size_t i = 0; i < n1; ++i) {
    long double pw = 1.0L;
    for (std::size_t k = 0; k < n1; ++k) {
      at(i, k) = pw;
      pw *= t[i];
    }
    for (std::size_t d = 0; d < 3; ++d) at(i, n1 + d) = p[i][static_cast<int>(d)];
  }
  for (std::size_t c = 0; c < n1; ++c) {
    std::size_t piv = c;
    for (std::size_t r = c + 1; r < n1; ++r)
      if (std::fabs(at(r, c)) > std::fabs(at(piv, c))) piv = r;
    for (std::size_t j = 0; j < w; ++j) std::swap(at(c, j), at(piv, j));
    for (std::size_t r = c + 1; r < n1; ++r) {
      const long double f = at(r, c) / at(c, c);
      for (std::size_t j = c; j < w; ++j) at(r, j) -= f * at(c, j);
    }
  }
  std::vector<Vec3> coef(n1, Vec3(0.0));
  for (std::size_t c = n1; c-- > 0;) {
    for (std::size_t d = 0; d < 3; ++d) {
      long double s = at(c, n1 + d);
      for (std::size_t j = c + 1; j < n1; ++j)
        s -= at(c, j) * static_cast<long double>(coef[j][static_cast<int>(d)]);
      coef[c][static_cast<int>(d)] = static_cast<double>(s / at(c, c));
    }
  }
  return coef;
}

/// order-th derivative of sum_k c_k t^k.
Vec3 monomialDerivative(const std::vector<Vec3>& c, double t, int order) {
  Vec3 r(0.0);
  for (std::size_t k = static_cast<std::size_t>(order); k < c.size(); ++k) {
    double f = 1.0;
    for (int j = 0; j < order; ++j) f *= static_cast<double>(k) - j;
    r += c[k] * (f * std::pow(t, static_cast<double>(k) - order));
  }
  return r;
}

TEST(LagrangeCurve, PassesThroughItsPoints) {
  std::mt19937 rng(31);
  for (std::size_t n1 = 2; n1 <= 10; ++n1) {
    const auto p = randomPoints(rng, n1);
    const auto t = randomParams(rng, n1, -1.0, 2.0);
    const LagrangeCurve c(p, t);
    EXPECT_EQ(c.degree(), static_cast<int>(n1) - 1);
    for (std::size_t i = 0; i < n1; ++i) test::expectComponentsNear(c.position(t[i]), p[i], 1e-14);
    EXPECT_EQ(c.domain().lo, *std::min_element(t.begin(), t.end()));
    EXPECT_EQ(c.domain().hi, *std::max_element(t.begin(), t.end()));
    EXPECT_EQ(c.controlPoints(), p);
    EXPECT_EQ(c.controlParams(), t);
  }
}

TEST(LagrangeCurve, MatchesVandermondeSolve) {
  std::mt19937 rng(32);
  for (std::size_t n1 = 2; n1 <= 9; ++n1)
    for (int trial = 0; trial < 3; ++trial) {
      const auto p = randomPoints(rng, n1);
      const auto t = randomParams(rng, n1, 0.0, 1.0);
      const LagrangeCurve c(p, t);
      const auto coef = vandermondeSolve(p, t);
      // Tolerance relative to the largest magnitude of each derivative over the
      // domain (high-degree interpolants have large derivatives).
      double scale[4] = {1.0, 1.0, 1.0, 1.0};
      for (int s = 0; s <= 50; ++s)
        for (int order = 0; order < 4; ++order) {
          const double x = c.domain().lo + c.domain().length() * s / 50.0;
          scale[order] = std::max(scale[order], glm::length(monomialDerivative(coef, x, order)));
        }
      for (int s = 0; s <= 50; ++s) {
        const double x = c.domain().lo + c.domain().length() * s / 50.0;
        const CurveDerivs d = c.evaluate(x);
        test::expectComponentsNear(d.p, monomialDerivative(coef, x, 0), 1e-10 * scale[0]);
        test::expectComponentsNear(d.d1, monomialDerivative(coef, x, 1), 1e-10 * scale[1]);
        test::expectComponentsNear(d.d2, monomialDerivative(coef, x, 2), 1e-10 * scale[2]);
        test::expectComponentsNear(d.d3, monomialDerivative(coef, x, 3), 1e-10 * scale[3]);
      }
    }
}

TEST(LagrangeCurve, LectureCubicEqualsGeometryTimesML) {
  // t = 0, 1/3, 2/3, 1: p(t) = P M_L T(t).
  std::mt19937 rng(33);
  const auto p = randomPoints(rng, 4);
  const LagrangeCurve c(p, {0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0});
  const std::array<Vec3, 4> g{p[0], p[1], p[2], p[3]};
  for (int s = 0; s <= 100; ++s) {
    const double t = s / 100.0;
    test::expectComponentsNear(c.position(t), evaluateCubic(CubicBasis::Lagrange, g, t), 1e-13);
  }
}

TEST(LagrangeCurve, DerivativesAccurateAtAndNearNodes) {
  // Exact data: the points of a known cubic, so every derivative has a closed form.
  const auto f = [](double t) { return Vec3(1 - 2 * t + 3 * t * t * t, t * t, 0.5 - t * t * t); };
  const auto f1 = [](double t) { return Vec3(-2 + 9 * t * t, 2 * t, -3 * t * t); };
  const auto f2 = [](double t) { return Vec3(18 * t, 2.0, -6 * t); };
  const Vec3 f3(18.0, 0.0, -6.0);
  // Degree 6 interpolant of a cubic: it is that cubic, higher coefficients vanish.
  const std::vector<double> t = {0.0, 0.13, 0.3, 0.52, 0.61, 0.8, 1.0};
  std::vector<Vec3> p;
  for (double x : t) p.push_back(f(x));
  const LagrangeCurve c(p, t);
  for (double node : t)
    for (double off : {0.0, 1e-15, -1e-13, 1e-10, 1e-7, -1e-4}) {
      const double x = std::clamp(node + off, 0.0, 1.0);
      const CurveDerivs d = c.evaluate(x);
      test::expectComponentsNear(d.p, f(x), 1e-13);
      test::expectComponentsNear(d.d1, f1(x), 1e-11);
      test::expectComponentsNear(d.d2, f2(x), 1e-9);
      test::expectComponentsNear(d.d3, f3, 1e-7);
    }
}

TEST(LagrangeCurve, DerivativesMatchFiniteDifferences) {
  std::mt19937 rng(34);
  const auto p = randomPoints(rng, 6);
  const auto t = randomParams(rng, 6, 0.0, 1.0);
  const LagrangeCurve c(p, t);
  const double lo = c.domain().lo, len = c.domain().length();
  const double h = 1e-5 * len;
  for (double s : {0.2, 0.45, 0.7}) {
    const double x = lo + s * len;
    const CurveDerivs d = c.evaluate(x), a = c.evaluate(x - h), b = c.evaluate(x + h);
    const double tol = 1e-5 * (1.0 + glm::length(d.d2));
    test::expectComponentsNear(d.d1, (b.p - a.p) / (2 * h), tol);
    test::expectComponentsNear(d.d2, (b.d1 - a.d1) / (2 * h), 1e-5 * (1.0 + glm::length(d.d3)));
  }
}

TEST(LagrangeCurve, EqualParamsNameBothIndices) {
  const std::vector<Vec3> p(4, Vec3(0.0));
  try {
    LagrangeCurve c(p, {0.0, 0.5, 0.25, 0.5});
    FAIL() << "expected CurveError";
  } catch (const CurveError& e) {
    EXPECT_EQ(e.input(), "params");
    EXPECT_STREQ(e.what(),
                 "Lagrange parameters t_1 and t_3 are equal (0.5); parameters must be distinct");
  }
  try {
    LagrangeCurve c(p, {2.0, 1.0, 2.0, 1.0});  // first pair in index order: t_0, t_2
    FAIL() << "expected CurveError";
  } catch (const CurveError& e) {
    EXPECT_STREQ(e.what(),
                 "Lagrange parameters t_0 and t_2 are equal (2); parameters must be distinct");
  }
}

TEST(LagrangeCurve, InvalidInputErrors) {
  try {
    LagrangeCurve c({Vec3(0.0)}, {0.0});
    FAIL();
  } catch (const CurveError& e) {
    EXPECT_EQ(e.input(), "points");
    EXPECT_STREQ(e.what(), "a Lagrange curve needs at least 2 points, got 1");
  }
  try {
    LagrangeCurve c({Vec3(0.0), Vec3(1.0), Vec3(2.0)}, {0.0, 1.0});
    FAIL();
  } catch (const CurveError& e) {
    EXPECT_EQ(e.input(), "params");
    EXPECT_STREQ(e.what(), "a Lagrange curve through 3 points needs 3 params, got 2");
  }
  try {
    LagrangeCurve c({Vec3(0.0), Vec3(1.0)}, {0.0, std::nan("")});
    FAIL();
  } catch (const CurveError& e) {
    EXPECT_EQ(e.input(), "params/1");
    EXPECT_STREQ(e.what(), "Lagrange parameter t_1 is not finite");
  }
  try {
    LagrangeCurve c({Vec3(0.0), Vec3(INFINITY, 0.0, 0.0)}, {0.0, 1.0});
    FAIL();
  } catch (const CurveError& e) {
    EXPECT_EQ(e.input(), "points/1");
  }
}

TEST(LagrangeCurve, BezierPiecesReproduceCurve) {
  std::mt19937 rng(35);
  for (std::size_t n1 = 2; n1 <= 10; ++n1) {
    const auto p = randomPoints(rng, n1);
    const auto t = randomParams(rng, n1, -0.5, 3.0);
    const LagrangeCurve c(p, t);
    const auto pieces = c.bezierPieces();
    ASSERT_EQ(pieces.size(), 1u);
    EXPECT_EQ(pieces[0].degree(), c.degree());
    EXPECT_EQ(pieces[0].t0, c.domain().lo);
    EXPECT_EQ(pieces[0].t1, c.domain().hi);
    for (int s = 0; s <= 100; ++s) {
      const double u = s / 100.0;
      const double x = pieces[0].t0 + u * (pieces[0].t1 - pieces[0].t0);
      test::expectComponentsNear(deCasteljau(pieces[0].points, u), c.position(x), 1e-10);
    }
  }
}

TEST(LagrangeCurve, ClampsOutsideDomainAndClones) {
  const LagrangeCurve c({Vec3(0.0), Vec3(1.0, 2.0, 0.0), Vec3(3.0, 0.0, 1.0)}, {0.0, 0.5, 1.0});
  test::expectComponentsNear(c.position(-5.0), Vec3(0.0), 0.0);
  test::expectComponentsNear(c.position(7.0), Vec3(3.0, 0.0, 1.0), 0.0);
  const auto d = c.clone();
  EXPECT_EQ(d->kind(), "lagrange");
  for (int s = 0; s <= 10; ++s) EXPECT_EQ(d->position(s / 10.0), c.position(s / 10.0));
}

}  // namespace
}  // namespace ct
