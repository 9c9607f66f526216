#include "curve_test_support.h"
#include "curves/trajectories.h"

#include "curves/check.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace ct {
namespace {

const Vec3 kP0(1.0, 2.0, -0.5);
const Vec3 kV0(3.0, 12.0, 1.5);
const Vec3 kG(0.0, -9.81, 0.0);

/// Independent reference: RK4 integration of p' = v, v' = g - k v from 0 to t.
std::pair<Vec3, Vec3> integrateDrag(Vec3 p, Vec3 v, const Vec3& g, double k, double t, int steps) {
  const double h = t / steps;
  auto acc = [&](const Vec3& vel) { return g - k * vel; };
  for (int i = 0; i < steps; ++i) {
    const Vec3 k1p = v, k1v = acc(v);
    const Vec3 k2p = v + 0.5 * h * k1v, k2v = acc(v + 0.5 * h * k1v);
    const Vec3 k3p = v + 0.5 * h * k2v, k3v = acc(v + 0.5 * h * k2v);
    const Vec3 k4p = v + h * k3v, k4v = acc(v + h * k3v);
    p += h / 6.0 * (k1p + 2.0 * k2p + 2.0 * k3p + k4p);
    v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
  }
  return {p, v};
}

TEST(Trajectories, BallisticMatchesEquationsOfMotion) {
  const double T = 2.5;
  const auto c = makeBallistic(kP0, kV0, kG, T);
  EXPECT_EQ(c->kind(), "ballistic");
  EXPECT_EQ(c->domain().lo, 0.0);
  EXPECT_EQ(c->domain().hi, T);
  for (int i = 0; i <= 50; ++i) {
    const double t = T * i / 50.0;
    const CurveDerivs d = c->evaluate(t);
    test::expectWithinDistance(d.p, kP0 + kV0 * t + 0.5 * kG * t * t, 1e-12);
    test::expectWithinDistance(d.d1, kV0 + kG * t, 1e-12);
    test::expectWithinDistance(d.d2, kG, 1e-12);
    test::expectWithinDistance(d.d3, Vec3(0.0), 1e-12);
  }
}

TEST(Trajectories, BallisticIsOneQuadraticPiece) {
  const double T = 1.75;
  const auto c = makeBallistic(kP0, kV0, kG, T);
  const auto pieces = c->bezierPieces();
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0].degree(), 2);
  EXPECT_EQ(pieces[0].t0, 0.0);
  EXPECT_EQ(pieces[0].t1, T);
  // Control points derived by hand: b1 is where the start tangent and end tangent meet.
  test::expectWithinDistance(pieces[0].points[0], kP0, 1e-14);
  test::expectWithinDistance(pieces[0].points[1], kP0 + kV0 * (T / 2), 1e-13);
  const Vec3 end = kP0 + kV0 * T + 0.5 * kG * T * T;
  test::expectWithinDistance(pieces[0].points[2], end, 1e-13);
  const auto cps = c->controlPoints();
  ASSERT_EQ(cps.size(), 2u);
  test::expectWithinDistance(cps[0], kP0, 1e-14);
  test::expectWithinDistance(cps[1], end, 1e-13);
  EXPECT_EQ(c->controlParams(), (std::vector<double>{0.0, T}));
}

TEST(Trajectories, BallisticRejectsBadInput) {
  test::expectCurveErrorContaining([] { makeBallistic(kP0, kV0, kG, 0.0); }, "duration", "got 0");
  test::expectCurveErrorContaining([] { makeBallistic(kP0, kV0, kG, -2.0); }, "duration", "positive");
  test::expectCurveErrorContaining([] { makeBallistic(kP0, kV0, kG, std::nan("")); }, "duration", "positive");
  test::expectCurveErrorContaining([] { makeBallistic(kP0, Vec3(std::nan(""), 0, 0), kG, 1.0); }, "v0", "finite");
  test::expectCurveErrorContaining(
      [] { makeBallistic(kP0, kV0, Vec3(0, std::numeric_limits<double>::infinity(), 0), 1.0); },
      "gravity", "finite");
}

TEST(Trajectories, DragSatisfiesOdeByFiniteDifferences) {
  const double k = 0.35;
  const DragTrajectory c(kP0, kV0, kG, k, 4.0);
  const double h = 1e-4;
  for (double t = 0.2; t < 3.8; t += 0.3) {
    const Vec3 pm = c.position(t - h), p = c.position(t), pp = c.position(t + h);
    const Vec3 v = (pp - pm) / (2 * h);
    const Vec3 a = (pp - 2.0 * p + pm) / (h * h);
    // a = g - k v, with v and a both from differences of positions only.
    test::expectWithinDistance(a, kG - k * v, 1e-4);
    const CurveDerivs d = c.evaluate(t);
    test::expectWithinDistance(d.d1, v, 1e-6);
    test::expectWithinDistance(d.d2, a, 1e-4);
    test::expectWithinDistance(d.d2, kG - k * d.d1, 1e-12);
    const Vec3 jerk = (c.evaluate(t + h).d2 - c.evaluate(t - h).d2) / (2 * h);
    test::expectWithinDistance(d.d3, jerk, 1e-6);
  }
}

TEST(Trajectories, DragMatchesNumericalIntegration) {
  for (double k : {1e-7, 0.01, 0.0999, 0.1, 0.1001, 0.7, 3.0}) {
    const DragTrajectory c(kP0, kV0, kG, k, 3.0);
    for (double t : {0.05, 0.9, 3.0}) {
      const auto [p, v] = integrateDrag(kP0, kV0, kG, k, t, 4000);
      const CurveDerivs d = c.evaluate(t);
      test::expectWithinDistance(d.p, p, 1e-10);
      test::expectWithinDistance(d.d1, v, 1e-10);
    }
  }
}

TEST(Trajectories, DragTendsToBallisticAsDragVanishes) {
  const double T = 3.0;
  const auto ballistic = makeBallistic(kP0, kV0, kG, T);
  // k == 0 is the ballistic curve itself (no division by zero).
  const DragTrajectory zero(kP0, kV0, kG, 0.0, T);
  double previous = std::numeric_limits<double>::infinity();
  for (double k : {1e-1, 1e-2, 1e-3, 1e-4, 1e-6}) {
    const DragTrajectory c(kP0, kV0, kG, k, T);
    double dev = 0.0;
    for (int i = 0; i <= 30; ++i) {
      const double t = T * i / 30.0;
      dev = std::max(dev, glm::length(c.position(t) - ballistic->position(t)));
    }
    EXPECT_LT(dev, previous);
    // First order in k: |p_k - p_0| ~ k |v0 t^2 / 2 + g t^3 / 6| <= k * 60 here.
    EXPECT_LT(dev, 60.0 * k);
    previous = dev;
  }
  for (int i = 0; i <= 30; ++i) {
    const double t = T * i / 30.0;
    const CurveDerivs a = zero.evaluate(t), b = ballistic->evaluate(t);
    test::expectWithinDistance(a.p, b.p, 1e-12);
    test::expectWithinDistance(a.d1, b.d1, 1e-12);
    test::expectWithinDistance(a.d2, b.d2, 1e-12);
  }
}

TEST(Trajectories, DragReachesTerminalVelocity) {
  const double k = 2.0;
  const DragTrajectory c(kP0, kV0, kG, k, 25.0);
  test::expectWithinDistance(c.evaluate(25.0).d1, kG / k, 1e-12);
  test::expectWithinDistance(c.evaluate(25.0).d2, Vec3(0.0), 1e-12);
  // Far along, p advances by g/k per second.
  test::expectWithinDistance(c.position(25.0) - c.position(24.0), kG / k, 1e-12);
}

TEST(Trajectories, DragTransformedKeepsAffineFrame) {
  const DragTrajectory c(kP0, kV0, kG, 0.4, 2.0);
  Affine a;
  a.linear = glm::dmat3(0.0, 2.0, 0.0, -1.0, 0.0, 0.0, 0.3, 0.0, 1.5);
  a.offset = Vec3(4.0, -1.0, 2.0);
  Affine b;
  b.linear = glm::dmat3(1.0, 0.0, 0.5, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
  b.offset = Vec3(-1.0, 0.0, 0.0);
  const auto ta = c.transformed(a);
  const auto tba = ta->transformed(b);  // b after a
  for (double t : {0.0, 0.3, 1.1, 2.0}) {
    const CurveDerivs d = c.evaluate(t);
    const CurveDerivs e = ta->evaluate(t);
    test::expectWithinDistance(e.p, a.applyPoint(d.p), 1e-12);
    test::expectWithinDistance(e.d1, a.applyVector(d.d1), 1e-12);
    test::expectWithinDistance(e.d2, a.applyVector(d.d2), 1e-12);
    test::expectWithinDistance(tba->position(t), b.applyPoint(a.applyPoint(d.p)), 1e-12);
  }
  test::expectWithinDistance(ta->controlPoints()[1], a.applyPoint(c.position(2.0)), 1e-12);
  EXPECT_EQ(ta->kind(), "drag_trajectory");
  test::expectWithinDistance(c.clone()->position(1.3), c.position(1.3), 0.0);
}

TEST(Trajectories, DragRejectsBadInput) {
  test::expectCurveErrorContaining([] { DragTrajectory(kP0, kV0, kG, -0.1, 1.0); }, "drag", ">= 0");
  test::expectCurveErrorContaining([] { DragTrajectory(kP0, kV0, kG, std::nan(""), 1.0); }, "drag", ">= 0");
  test::expectCurveErrorContaining([] { DragTrajectory(kP0, kV0, kG, 0.1, 0.0); }, "duration", "positive");
  test::expectCurveErrorContaining([] { DragTrajectory(Vec3(std::nan(""), 0, 0), kV0, kG, 0.1, 1.0); }, "p0",
                   "finite");
}

}  // namespace
}  // namespace ct
