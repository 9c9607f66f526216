#include "curve_test_support.h"
#include "curves/bezier.h"

#include "curves/catmull_rom.h"
#include "curves/check.h"
#include "curves/piecewise_bezier_curve.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ct {
namespace {

std::vector<Vec3> randomPoints(std::mt19937& rng, std::size_t count) {
  std::uniform_real_distribution<double> d(-2.0, 2.0);
  std::vector<Vec3> out(count);
  for (Vec3& p : out) p = Vec3(d(rng), d(rng), d(rng));
  return out;
}

double binomial(int n, int k) {
  double r = 1.0;
  for (int j = 1; j <= k; ++j) r = r * (n - k + j) / j;
  return r;
}

/// Independent reference: the Bernstein form expanded into monomials,
/// c_k = sum_{i <= k} b_i C(n, i) C(n - i, k - i) (-1)^(k - i), differentiated term by term.
Vec3 monomialDerivative(const std::vector<Vec3>& b, double u, int order) {
  const int n = static_cast<int>(b.size()) - 1;
  Vec3 r(0.0);
  for (int k = order; k <= n; ++k) {
    Vec3 c(0.0);
    for (int i = 0; i <= k; ++i)
      c += b[i] * (binomial(n, i) * binomial(n - i, k - i) * ((k - i) % 2 ? -1.0 : 1.0));
    double falling = 1.0;
    for (int j = 0; j < order; ++j) falling *= k - j;
    r += c * falling * std::pow(u, k - order);
  }
  return r;
}

TEST(Bezier, BernsteinMatchesLectureCubics) {
  for (double u : {0.0, 0.1, 0.37, 0.5, 0.9, 1.0}) {
    const double v = 1.0 - u;
    EXPECT_NEAR(bernstein(3, 0, u), v * v * v, 1e-15);
    EXPECT_NEAR(bernstein(3, 1, u), 3 * v * v * u, 1e-15);
    EXPECT_NEAR(bernstein(3, 2, u), 3 * v * u * u, 1e-15);
    EXPECT_NEAR(bernstein(3, 3, u), u * u * u, 1e-15);
    EXPECT_EQ(bernstein(0, 0, u), 1.0);
    EXPECT_EQ(bernstein(3, 4, u), 0.0);
    EXPECT_EQ(bernstein(3, -1, u), 0.0);
  }
  EXPECT_NEAR(bernstein(10, 4, 0.3), 210.0 * std::pow(0.7, 6) * std::pow(0.3, 4), 1e-14);
}

TEST(Bezier, DeCasteljauEqualsBernsteinSum) {
  std::mt19937 rng(1);
  for (int n = 0; n <= 10; ++n) {
    const auto b = randomPoints(rng, n + 1);
    for (int s = 0; s <= 40; ++s) {
      const double u = s / 40.0;
      Vec3 sum(0.0);
      for (int i = 0; i <= n; ++i) sum += bernstein(n, i, u) * b[i];
      test::expectComponentsNear(deCasteljau(b, u), sum, 1e-12);
      test::expectComponentsNear(evaluateBezier(b, u).p, sum, 1e-12);
    }
  }
}

TEST(Bezier, EvaluateDerivativesMatchMonomialExpansion) {
  std::mt19937 rng(2);
  for (int n = 0; n <= 8; ++n) {
    const auto b = randomPoints(rng, n + 1);
    for (double u : {0.0, 0.2, 0.5, 0.77, 1.0}) {
      const CurveDerivs d = evaluateBezier(b, u);
      const double tol = 1e-10 * std::pow(2.0, n);
      test::expectComponentsNear(d.p, monomialDerivative(b, u, 0), tol);
      test::expectComponentsNear(d.d1, monomialDerivative(b, u, 1), tol);
      test::expectComponentsNear(d.d2, monomialDerivative(b, u, 2), tol);
      test::expectComponentsNear(d.d3, monomialDerivative(b, u, 3), tol);
    }
  }
}

TEST(Bezier, EndTangentsOfCubic) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const auto p = randomPoints(rng, 4);
    test::expectComponentsNear(evaluateBezier(p, 0.0).d1, 3.0 * (p[1] - p[0]), 1e-13);
    test::expectComponentsNear(evaluateBezier(p, 1.0).d1, 3.0 * (p[3] - p[2]), 1e-13);
    test::expectComponentsNear(evaluateBezier(p, 0.0).p, p[0], 1e-15);
    test::expectComponentsNear(evaluateBezier(p, 1.0).p, p[3], 1e-15);
  }
}

TEST(Bezier, SubdivisionHalvesReproduceCurve) {
  std::mt19937 rng(4);
  for (int n = 0; n <= 7; ++n) {
    const auto b = randomPoints(rng, n + 1);
    for (double split : {0.25, 0.5, 0.8}) {
      const auto [left, right] = subdivideBezier(b, split);
      ASSERT_EQ(left.size(), b.size());
      ASSERT_EQ(right.size(), b.size());
      for (int s = 0; s <= 20; ++s) {
        const double v = s / 20.0;
        test::expectComponentsNear(deCasteljau(left, v), deCasteljau(b, split * v), 1e-12);
        test::expectComponentsNear(deCasteljau(right, v), deCasteljau(b, split + (1.0 - split) * v), 1e-12);
      }
    }
  }
}

TEST(Bezier, ElevationPreservesCurve) {
  std::mt19937 rng(5);
  for (int n = 0; n <= 7; ++n) {
    const auto b = randomPoints(rng, n + 1);
    const auto e = elevateBezier(b);
    ASSERT_EQ(e.size(), b.size() + 1);
    const auto e2 = elevateBezier(e);
    for (int s = 0; s <= 30; ++s) {
      const double u = s / 30.0;
      test::expectComponentsNear(deCasteljau(e, u), deCasteljau(b, u), 1e-12);
      test::expectComponentsNear(deCasteljau(e2, u), deCasteljau(b, u), 1e-12);
    }
  }
}

TEST(Bezier, HodographMatchesFiniteDifferences) {
  std::mt19937 rng(6);
  const double h = 1e-5;
  for (int n = 0; n <= 6; ++n) {
    const auto b = randomPoints(rng, n + 1);
    const auto hodo = bezierHodograph(b);
    EXPECT_EQ(hodo.size(), n == 0 ? 1u : static_cast<std::size_t>(n));
    for (double u : {0.1, 0.3, 0.5, 0.9}) {
      const Vec3 fd = (deCasteljau(b, u + h) - deCasteljau(b, u - h)) / (2.0 * h);
      test::expectComponentsNear(deCasteljau(hodo, u), fd, 1e-8);
    }
  }
}

TEST(Bezier, SamplesLieInHullBounds) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 1 + trial % 8;
    const auto b = randomPoints(rng, n + 1);
    const Aabb box = bezierHullBounds(b);
    // The box is exactly the componentwise min/max of the control points.
    for (int axis = 0; axis < 3; ++axis) {
      double lo = b[0][axis], hi = b[0][axis];
      for (const Vec3& p : b) {
        lo = std::min(lo, p[axis]);
        hi = std::max(hi, p[axis]);
      }
      EXPECT_EQ(box.lo[axis], lo);
      EXPECT_EQ(box.hi[axis], hi);
    }
    for (int s = 0; s <= 200; ++s) EXPECT_TRUE(box.contains(deCasteljau(b, s / 200.0), 1e-12));
  }
}

TEST(PiecewiseBezier, SingleCurveWithoutDegree) {
  std::mt19937 rng(8);
  const auto b = randomPoints(rng, 6);
  const auto c = makeBezier(b);
  EXPECT_EQ(c->kind(), "bezier");
  EXPECT_EQ(c->domain().lo, 0.0);
  EXPECT_EQ(c->domain().hi, 1.0);
  EXPECT_TRUE(c->joints().empty());
  ASSERT_EQ(c->bezierPieces().size(), 1u);
  EXPECT_EQ(c->bezierPieces()[0].degree(), 5);
  EXPECT_FALSE(c->nativeForm().has_value());  // degree 5 is no native basis
  const auto params = c->controlParams();
  ASSERT_EQ(params.size(), 6u);
  for (int i = 0; i <= 5; ++i) EXPECT_NEAR(params[i], i / 5.0, 1e-15);
  for (int s = 0; s <= 10; ++s) test::expectComponentsNear(c->position(s / 10.0), deCasteljau(b, s / 10.0), 1e-14);
  // Outside the domain t is clamped.
  test::expectComponentsNear(c->position(-1.0), b.front(), 0.0);
  test::expectComponentsNear(c->position(2.0), b.back(), 0.0);
}

TEST(PiecewiseBezier, PieceRangesAndEvaluation) {
  std::mt19937 rng(9);
  const auto b = randomPoints(rng, 10);  // degree 3, 3 pieces
  const auto curve = makeBezier(b, 3);
  const auto* c = dynamic_cast<const PiecewiseBezierCurve*>(curve.get());
  ASSERT_NE(c, nullptr);
  ASSERT_EQ(c->pieces().size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(c->pieces()[k].t0, k / 3.0, 1e-15);
    EXPECT_NEAR(c->pieces()[k].t1, (k + 1) / 3.0, 1e-15);
    for (int j = 0; j < 4; ++j) EXPECT_EQ(c->pieces()[k].points[j], b[3 * k + j]);
  }
  ASSERT_EQ(c->joints().size(), 2u);
  EXPECT_NEAR(c->joints()[0], 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(c->joints()[1], 2.0 / 3.0, 1e-15);

  // Side selects the piece at a joint.
  const double j1 = c->joints()[0];
  EXPECT_EQ(c->pieceAt(j1, Side::Right), 1u);
  EXPECT_EQ(c->pieceAt(j1, Side::Left), 0u);
  EXPECT_EQ(c->pieceAt(0.0, Side::Left), 0u);
  EXPECT_EQ(c->pieceAt(1.0, Side::Right), 2u);
  EXPECT_EQ(c->pieceAt(0.5), 1u);
  // One-sided derivatives at the joint: 3(b3 - b2) / h from the left, 3(b4 - b3) / h from the right.
  const double h = 1.0 / 3.0;
  test::expectComponentsNear(c->evaluate(j1, Side::Left).d1, 3.0 * (b[3] - b[2]) / h, 1e-12);
  test::expectComponentsNear(c->evaluate(j1, Side::Right).d1, 3.0 * (b[4] - b[3]) / h, 1e-12);

  // Chain rule: derivatives with respect to the global t agree with finite differences.
  for (double t : {0.1, 0.5, 0.9}) {
    const CurveDerivs d = c->evaluate(t);
    const double e = 1e-5;
    const CurveDerivs a = c->evaluate(t - e), z = c->evaluate(t + e);
    test::expectComponentsNear(d.d1, (z.p - a.p) / (2 * e), 1e-6);
    test::expectComponentsNear(d.d2, (z.d1 - a.d1) / (2 * e), 1e-5);
    test::expectComponentsNear(d.d3, (z.d2 - a.d2) / (2 * e), 1e-4);
    // Independent: local derivative times (1/h)^k.
    const int k = static_cast<int>(c->pieceAt(t));
    const std::vector<Vec3> local(b.begin() + 3 * k, b.begin() + 3 * k + 4);
    const double u = (t - k * h) / h;
    test::expectComponentsNear(d.d2, monomialDerivative(local, u, 2) / (h * h), 1e-9);
    test::expectComponentsNear(d.d3, monomialDerivative(local, u, 3) / (h * h * h), 1e-8);
  }

  const auto nf = c->nativeForm();
  ASSERT_TRUE(nf.has_value());
  EXPECT_EQ(nf->basis, NativeForm::Basis::Bezier);
  EXPECT_EQ(nf->points, b);
  EXPECT_EQ(nf->segmentCount(), 3u);

  // Greville abscissae: i / 9 for a degree-3, 3-piece chain.
  const auto params = c->controlParams();
  ASSERT_EQ(params.size(), 10u);
  for (int i = 0; i < 10; ++i) EXPECT_NEAR(params[i], i / 9.0, 1e-15);
}

TEST(PiecewiseBezier, LinearAndQuadraticNativeForms) {
  std::mt19937 rng(10);
  const auto line = makeBezier(randomPoints(rng, 2));
  ASSERT_TRUE(line->nativeForm().has_value());
  EXPECT_EQ(line->nativeForm()->basis, NativeForm::Basis::Linear);
  const auto polyline = makeBezier(randomPoints(rng, 5), 1);
  ASSERT_TRUE(polyline->nativeForm().has_value());
  EXPECT_EQ(polyline->nativeForm()->basis, NativeForm::Basis::Linear);
  EXPECT_EQ(polyline->nativeForm()->segmentCount(), 4u);
  EXPECT_EQ(polyline->joints().size(), 3u);
  const auto quad = makeBezier(randomPoints(rng, 5), 2);
  EXPECT_FALSE(quad->nativeForm().has_value());
  EXPECT_EQ(quad->bezierPieces().size(), 2u);
}

TEST(PiecewiseBezier, ErrorMessages) {
  std::mt19937 rng(11);
  try {
    makeBezier(randomPoints(rng, 5), 3);
    FAIL() << "expected CurveError";
  } catch (const CurveError& e) {
    EXPECT_EQ(e.input(), "points");
    EXPECT_STREQ(e.what(), "a piecewise Bezier of degree 3 needs 3k+1 points, got 5");
  }
  try {
    makeBezier(randomPoints(rng, 1));
    FAIL() << "expected CurveError";
  } catch (const CurveError& e) {
    EXPECT_EQ(e.input(), "points");
    EXPECT_STREQ(e.what(), "a Bezier curve needs at least 2 points, got 1");
  }
  try {
    makeBezier(randomPoints(rng, 4), -2);
    FAIL() << "expected CurveError";
  } catch (const CurveError& e) {
    EXPECT_EQ(e.input(), "degree");
  }
  auto pts = randomPoints(rng, 4);
  pts[2].y = std::nan("");
  try {
    makeBezier(pts);
    FAIL() << "expected CurveError";
  } catch (const CurveError& e) {
    EXPECT_EQ(e.input(), "points/2");
  }
}

TEST(PiecewiseBezier, ConstructorChecksInvariants) {
  BezierPiece a{0.0, 0.5, {Vec3(0.0), Vec3(1.0)}};
  BezierPiece b{0.6, 1.0, {Vec3(1.0), Vec3(2.0)}};  // gap between 0.5 and 0.6
  EXPECT_THROW(PiecewiseBezierCurve("x", {a, b}, {}, {}), std::logic_error);
  EXPECT_THROW(PiecewiseBezierCurve("x", {}, {}, {}), std::logic_error);
  BezierPiece backwards{1.0, 0.0, {Vec3(0.0), Vec3(1.0)}};
  EXPECT_THROW(PiecewiseBezierCurve("x", {backwards}, {}, {}), std::logic_error);
}

TEST(PiecewiseBezier, CloneIsIndependentCopy) {
  std::mt19937 rng(12);
  const auto c = makeBezier(randomPoints(rng, 7), 3);
  const auto d = c->clone();
  for (int s = 0; s <= 10; ++s) EXPECT_EQ(c->position(s / 10.0), d->position(s / 10.0));
  EXPECT_EQ(c->controlPoints(), d->controlPoints());
  EXPECT_EQ(d->kind(), "bezier");
}

TEST(PiecewiseBezier, SharedCopiesAreRebuiltExactly) {
  // The curve keeps each user point once; what controlPoints() and nativeForm() return
  // must still be the input, bit for bit, also after a transform.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::vector<Vec3> pts;
  for (int i = 0; i < 25; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
  const auto c = makeBezier(pts, 3);
  EXPECT_EQ(c->controlPoints(), pts);
  const std::optional<NativeForm> nf = c->nativeForm();
  ASSERT_TRUE(nf.has_value());
  EXPECT_EQ(nf->points, pts);
  ASSERT_EQ(nf->segmentParams.size(), 9u);
  for (int k = 0; k <= 8; ++k) EXPECT_EQ(nf->segmentParams[static_cast<std::size_t>(k)], k / 8.0);
  const Affine a{glm::dmat3(2.0, 0.5, 0.0, -0.5, 1.0, 0.25, 0.0, 0.0, 3.0), Vec3(1.0, -2.0, 0.5)};
  const auto t = c->transformed(a);
  std::vector<Vec3> moved;
  for (const Vec3& p : pts) moved.push_back(a.applyPoint(p));
  EXPECT_EQ(t->controlPoints(), moved);
  EXPECT_EQ(t->nativeForm()->points, moved);
  EXPECT_EQ(c->clone()->controlPoints(), pts);

  // Catmull-Rom: control points as given, native points = them plus a phantom at each end.
  const std::vector<Vec3> six(pts.begin(), pts.begin() + 6);
  const auto cr = makeCatmullRom(six, 0.0);
  EXPECT_EQ(cr->controlPoints(), six);
  const std::vector<Vec3> crNative = cr->nativeForm()->points;
  ASSERT_EQ(crNative.size(), 8u);
  EXPECT_EQ(std::vector<Vec3>(crNative.begin() + 1, crNative.end() - 1), six);

  // Pieces that do not meet are no chain: the given control points come back as given.
  BezierPiece p0{0.0, 0.5, {Vec3(0), Vec3(1, 0, 0)}}, p1{0.5, 1.0, {Vec3(1, 1, 0), Vec3(2, 1, 0)}};
  const std::vector<Vec3> given{Vec3(0), Vec3(1, 0, 0), Vec3(2, 1, 0)};
  const PiecewiseBezierCurve gap("test", {p0, p1}, given, {0.0, 0.5, 1.0});
  EXPECT_EQ(gap.controlPoints(), given);
  // And control points that merely equal a chain of pieces are still returned exactly.
  const PiecewiseBezierCurve chain("test", {p0, BezierPiece{0.5, 1.0, {Vec3(1, 0, 0), Vec3(2, 1, 0)}}}, given,
                                   {0.0, 0.5, 1.0});
  EXPECT_EQ(chain.controlPoints(), given);
}

}  // namespace
}  // namespace ct
