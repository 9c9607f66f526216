#include "curve_test_support.h"
#include "curves/basis_matrices.h"
#include "curves/check.h"
#include "curves/piecewise_bezier_curve.h"

#include <gtest/gtest.h>

#include <random>

namespace ct {
namespace {

std::array<Vec3, 4> randomGeometry(std::mt19937& rng) {
  std::uniform_real_distribution<double> d(-3.0, 3.0);
  std::array<Vec3, 4> g;
  for (Vec3& p : g) p = Vec3(d(rng), d(rng), d(rng));
  return g;
}

TEST(Hermite, ReproducesEndPointsAndTangents) {
  std::mt19937 rng(41);
  for (int trial = 0; trial < 20; ++trial) {
    const auto g = randomGeometry(rng);  // p0, p1, s0, s1
    const auto c = makeHermite(g[0], g[1], g[2], g[3]);
    const CurveDerivs a = c->evaluate(0.0), b = c->evaluate(1.0);
    test::expectComponentsNear(a.p, g[0], 1e-14);
    test::expectComponentsNear(b.p, g[1], 1e-14);
    test::expectComponentsNear(a.d1, g[2], 1e-13);
    test::expectComponentsNear(b.d1, g[3], 1e-13);
  }
}

TEST(Hermite, EqualsLectureGeometryTimesMH) {
  // p(t) = G M_H T(t), G = (p0, p3, s0, s3), M_H typed in from the lecture.
  const double mh[4][4] = {{1, 0, -3, 2}, {0, 0, 3, -2}, {0, 1, -2, 1}, {0, 0, -1, 1}};
  std::mt19937 rng(42);
  for (int trial = 0; trial < 10; ++trial) {
    const auto g = randomGeometry(rng);
    const auto c = makeHermite(g[0], g[1], g[2], g[3]);
    for (int s = 0; s <= 100; ++s) {
      const double t = s / 100.0;
      const double T[4] = {1.0, t, t * t, t * t * t};
      const double dT[4] = {0.0, 1.0, 2 * t, 3 * t * t};
      const double ddT[4] = {0.0, 0.0, 2.0, 6 * t};
      Vec3 p(0.0), v(0.0), acc(0.0);
      for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 4; ++k) {
          p += g[i] * (mh[i][k] * T[k]);
          v += g[i] * (mh[i][k] * dT[k]);
          acc += g[i] * (mh[i][k] * ddT[k]);
        }
      const CurveDerivs d = c->evaluate(t);
      test::expectComponentsNear(d.p, p, 1e-13);
      test::expectComponentsNear(d.d1, v, 1e-12);
      test::expectComponentsNear(d.d2, acc, 1e-12);
      test::expectComponentsNear(d.p, evaluateCubic(CubicBasis::Hermite, g, t), 1e-13);
    }
  }
}

TEST(Hermite, DescribesItself) {
  const Vec3 p0(0, 0, 0), p1(1, 2, 3), s0(1, 0, 0), s1(0, 1, 0);
  const auto c = makeHermite(p0, p1, s0, s1);
  EXPECT_EQ(c->kind(), "hermite");
  EXPECT_EQ(c->domain().lo, 0.0);
  EXPECT_EQ(c->domain().hi, 1.0);
  EXPECT_EQ(c->controlPoints(), (std::vector<Vec3>{p0, p1}));
  EXPECT_EQ(c->controlParams(), (std::vector<double>{0.0, 1.0}));
  const auto nf = c->nativeForm();
  ASSERT_TRUE(nf.has_value());
  EXPECT_EQ(nf->basis, NativeForm::Basis::Hermite);
  EXPECT_EQ(nf->points, (std::vector<Vec3>{p0, p1}));
  EXPECT_EQ(nf->tangents, (std::vector<Vec3>{s0, s1}));
  EXPECT_EQ(nf->segmentParams, (std::vector<double>{0.0, 1.0}));
  const auto pieces = c->bezierPieces();
  ASSERT_EQ(pieces.size(), 1u);
  test::expectComponentsNear(pieces[0].points[1], p0 + s0 / 3.0, 1e-15);
  test::expectComponentsNear(pieces[0].points[2], p1 - s1 / 3.0, 1e-15);
}

TEST(Hermite, NonFiniteInputIsAnError) {
  const Vec3 bad(NAN, 0, 0);
  try {
    makeHermite(Vec3(0.0), Vec3(1.0), bad, Vec3(0.0));
    FAIL();
  } catch (const CurveError& e) {
    EXPECT_EQ(e.input(), "tangents");
  }
  EXPECT_THROW(makeHermite(bad, Vec3(1.0), Vec3(0.0), Vec3(0.0)), CurveError);
}

}  // namespace
}  // namespace ct
