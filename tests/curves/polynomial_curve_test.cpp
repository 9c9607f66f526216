#include "curve_test_support.h"
#include "curves/polynomial_curve.h"

#include "curves/bezier.h"
#include "curves/check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ct {
namespace {

std::vector<Vec3> randomCoefficients(std::mt19937& rng, std::size_t count) {
  std::uniform_real_distribution<double> d(-2.0, 2.0);
  std::vector<Vec3> out(count);
  for (Vec3& p : out) p = Vec3(d(rng), d(rng), d(rng));
  return out;
}

/// Direct power sum of the order-th derivative, independent of Horner.
Vec3 powerSum(const std::vector<Vec3>& c, double t, int order) {
  Vec3 r(0.0);
  for (std::size_t k = static_cast<std::size_t>(order); k < c.size(); ++k) {
    double f = 1.0;
    for (int j = 0; j < order; ++j) f *= static_cast<double>(k) - j;
    r += c[k] * (f * std::pow(t, static_cast<double>(k) - order));
  }
  return r;
}

TEST(PolynomialCurve, HornerMatchesPowerSum) {
  std::mt19937 rng(51);
  for (std::size_t n1 = 1; n1 <= 9; ++n1) {
    const auto c = randomCoefficients(rng, n1);
    const PolynomialCurve curve(c, {-1.0, 2.0});
    EXPECT_EQ(curve.degree(), static_cast<int>(n1) - 1);
    for (int s = 0; s <= 30; ++s) {
      const double t = -1.0 + 3.0 * s / 30.0;
      const CurveDerivs d = curve.evaluate(t);
      const double tol = 1e-12 * std::pow(2.0, 2.0 * n1);
      test::expectComponentsNear(d.p, powerSum(c, t, 0), tol);
      test::expectComponentsNear(d.d1, powerSum(c, t, 1), tol);
      test::expectComponentsNear(d.d2, powerSum(c, t, 2), tol);
      test::expectComponentsNear(d.d3, powerSum(c, t, 3), tol);
    }
  }
}

TEST(PolynomialCurve, ClosedFormCubic) {
  // p(t) = (1 + 2t - t^3, t^2, 3) on [0, 1].
  const PolynomialCurve c({Vec3(1, 0, 3), Vec3(2, 0, 0), Vec3(0, 1, 0), Vec3(-1, 0, 0)});
  const CurveDerivs d = c.evaluate(0.5);
  test::expectComponentsNear(d.p, Vec3(1 + 1 - 0.125, 0.25, 3), 1e-15);
  test::expectComponentsNear(d.d1, Vec3(2 - 0.75, 1.0, 0), 1e-15);
  test::expectComponentsNear(d.d2, Vec3(-3.0, 2.0, 0), 1e-15);
  test::expectComponentsNear(d.d3, Vec3(-6.0, 0.0, 0), 1e-15);
  // Clamped to the domain.
  test::expectComponentsNear(c.position(4.0), Vec3(2.0, 1.0, 3.0), 1e-15);
}

TEST(PolynomialCurve, BezierPiecesReproduceCurve) {
  std::mt19937 rng(52);
  for (std::size_t n1 = 1; n1 <= 8; ++n1) {
    const auto c = randomCoefficients(rng, n1);
    const PolynomialCurve curve(c, {0.5, 2.5});
    const auto pieces = curve.bezierPieces();
    ASSERT_EQ(pieces.size(), 1u);
    EXPECT_EQ(pieces[0].degree(), curve.degree());
    EXPECT_EQ(pieces[0].t0, 0.5);
    EXPECT_EQ(pieces[0].t1, 2.5);
    for (int s = 0; s <= 40; ++s) {
      const double u = s / 40.0;
      test::expectComponentsNear(deCasteljau(pieces[0].points, u), powerSum(c, 0.5 + 2.0 * u, 0), 1e-10);
    }
    EXPECT_EQ(curve.controlPoints(), pieces[0].points);
    const auto params = curve.controlParams();
    ASSERT_EQ(params.size(), n1);
    for (std::size_t i = 0; i < n1; ++i)
      EXPECT_NEAR(params[i], n1 == 1 ? 0.5 : 0.5 + 2.0 * i / (n1 - 1.0), 1e-15);
  }
}

TEST(PolynomialCurve, KnownBernsteinCoefficients) {
  // t^2 on [0, 1] has Bezier points 0, 0, 1 (with x = t: 0, 1/2, 1).
  const PolynomialCurve c({Vec3(0.0), Vec3(1, 0, 0), Vec3(0, 1, 0)});
  const auto b = c.bezierPieces()[0].points;
  ASSERT_EQ(b.size(), 3u);
  test::expectComponentsNear(b[0], Vec3(0, 0, 0), 1e-15);
  test::expectComponentsNear(b[1], Vec3(0.5, 0, 0), 1e-15);
  test::expectComponentsNear(b[2], Vec3(1, 1, 0), 1e-15);
}

TEST(PolynomialCurve, InvalidInput) {
  try {
    PolynomialCurve c({});
    FAIL();
  } catch (const CurveError& e) {
    EXPECT_EQ(e.input(), "coefficients");
  }
  EXPECT_THROW(PolynomialCurve({Vec3(NAN, 0, 0)}), CurveError);
  EXPECT_THROW(PolynomialCurve({Vec3(0.0)}, {1.0, 1.0}), CurveError);
}

}  // namespace
}  // namespace ct
