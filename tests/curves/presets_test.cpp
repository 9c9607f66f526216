#include "curve_test_support.h"
#include "curves/presets.h"

#include "curves/analysis.h"
#include "curves/check.h"

#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace ct {
namespace {

const double kPi = glm::pi<double>();

/// The curve's derivatives agree with central differences of its positions.
void expectDerivativesMatchDifferences(const Curve& c) {
  const Interval dom = c.domain();
  const double h = 1e-5 * dom.length();
  for (int i = 1; i < 20; ++i) {
    const double t = dom.lo + dom.length() * i / 20.0;
    const CurveDerivs d = c.evaluate(t);
    const CurveDerivs m = c.evaluate(t - h), p = c.evaluate(t + h);
    const double scale = 1.0 + glm::length(d.d1) + glm::length(d.d2) + glm::length(d.d3);
    test::expectWithinDistance(d.d1, (p.p - m.p) / (2 * h), 1e-6 * scale);
    test::expectWithinDistance(d.d2, (p.d1 - m.d1) / (2 * h), 1e-6 * scale);
    test::expectWithinDistance(d.d3, (p.d2 - m.d2) / (2 * h), 1e-6 * scale);
  }
}

TEST(Presets, CircleLiesOnItsCircle) {
  const Vec3 center(1.0, -2.0, 0.5);
  const Vec3 normal = glm::normalize(Vec3(1.0, 2.0, 3.0));
  const double r = 2.5;
  const auto c = makeCircle(center, r, Vec3(1.0, 2.0, 3.0));
  EXPECT_EQ(c->kind(), "circle");
  EXPECT_EQ(c->domain().lo, 0.0);
  EXPECT_EQ(c->domain().hi, 1.0);
  for (int i = 0; i <= 40; ++i) {
    const Vec3 p = c->position(i / 40.0);
    EXPECT_NEAR(glm::length(p - center), r, 1e-12);
    EXPECT_NEAR(glm::dot(p - center, normal), 0.0, 1e-12);
  }
  // Counter-clockwise about the normal, constant speed 2 pi r.
  const CurveDerivs d = c->evaluate(0.1);
  EXPECT_GT(glm::dot(glm::cross(d.p - center, d.d1), normal), 0.0);
  EXPECT_NEAR(glm::length(d.d1), 2 * kPi * r, 1e-11);
  test::expectWithinDistance(c->position(0.0), c->position(1.0), 1e-12);
  expectDerivativesMatchDifferences(*c);
}

TEST(Presets, DefaultCircleIsInTheXyPlane) {
  const auto c = makeCircle(Vec3(0.0), 1.0);
  test::expectWithinDistance(c->position(0.0), Vec3(1, 0, 0), 1e-15);
  test::expectWithinDistance(c->position(0.25), Vec3(0, 1, 0), 1e-15);
  test::expectWithinDistance(c->position(0.5), Vec3(-1, 0, 0), 1e-15);
}

TEST(Presets, CircleArcLengthAndCurvature) {
  for (double r : {0.01, 1.0, 37.5}) {
    const auto c = makeCircle(Vec3(3.0, 0.0, -1.0), r, Vec3(0.0, 1.0, 0.2));
    EXPECT_NEAR(arcLength(*c), 2 * kPi * r, 1e-9 * 2 * kPi * r);
    EXPECT_NEAR(arcLength(*c, 0.0, 0.25), 0.5 * kPi * r, 1e-9 * r);
    for (double t : {0.0, 0.13, 0.5, 0.9}) EXPECT_NEAR(curvature(*c, t), 1.0 / r, 1e-9 / r);
  }
}

TEST(Presets, HelixArcLengthAndCurvature) {
  const double r = 1.5, pitch = 0.7, turns = 3.25;
  const Vec3 center(0.0, 1.0, -2.0);
  const auto c = makeHelix(center, r, pitch, turns);
  EXPECT_EQ(c->kind(), "helix");
  EXPECT_EQ(c->domain().hi, turns);
  const double expected = turns * std::sqrt(std::pow(2 * kPi * r, 2) + pitch * pitch);
  EXPECT_NEAR(arcLength(*c), expected, 1e-9 * expected);
  const double b = pitch / (2 * kPi);
  for (double t : {0.0, 0.4, 1.7, 3.25}) {
    EXPECT_NEAR(curvature(*c, t), r / (r * r + b * b), 1e-12);
    const Vec3 p = c->position(t);
    test::expectWithinDistance(p, center + Vec3(r * std::cos(2 * kPi * t), r * std::sin(2 * kPi * t), pitch * t),
               1e-12);
  }
  expectDerivativesMatchDifferences(*c);
}

TEST(Presets, SpiralIsTheLecturesCurve) {
  const auto c = makeSpiral(-1.0, 7.0);
  EXPECT_EQ(c->kind(), "spiral");
  for (double t : {-1.0, 0.0, 2.5, 7.0}) test::expectWithinDistance(c->position(t), Vec3(t, std::cos(t), std::sin(t)), 1e-15);
  // |p'| = |(1, -sin t, cos t)| = sqrt 2, and it is a helix of radius 1, slope 1: kappa = 1/2.
  EXPECT_NEAR(arcLength(*c), 8.0 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(curvature(*c, 1.234), 0.5, 1e-14);
  expectDerivativesMatchDifferences(*c);
}

TEST(Presets, TransformCommutesWithEvaluation) {
  const auto c = makeHelix(Vec3(1.0, 0.0, 0.0), 0.8, 0.3, 2.0);
  Affine a;
  a.linear = glm::dmat3(2.0, 0.0, 0.0, 0.5, 1.0, 0.0, 0.0, -1.0, 3.0);
  a.offset = Vec3(0.0, 5.0, -1.0);
  const auto t = c->transformed(a);
  EXPECT_EQ(t->kind(), "helix");
  for (double s : {0.0, 0.7, 1.3, 2.0}) {
    const CurveDerivs d = c->evaluate(s), e = t->evaluate(s);
    test::expectWithinDistance(e.p, a.applyPoint(d.p), 1e-12);
    test::expectWithinDistance(e.d1, a.applyVector(d.d1), 1e-12);
    test::expectWithinDistance(e.d2, a.applyVector(d.d2), 1e-11);
    test::expectWithinDistance(e.d3, a.applyVector(d.d3), 1e-10);
  }
  const auto cps = t->controlPoints();
  ASSERT_EQ(cps.size(), 2u);
  test::expectWithinDistance(cps[1], a.applyPoint(c->position(2.0)), 1e-12);
  EXPECT_EQ(t->controlParams(), (std::vector<double>{0.0, 2.0}));
  test::expectWithinDistance(c->clone()->position(0.3), c->position(0.3), 0.0);
}

TEST(Presets, EvaluationClampsToTheDomain) {
  const auto c = makeSpiral(0.0, 1.0);
  test::expectWithinDistance(c->position(-3.0), c->position(0.0), 0.0);
  test::expectWithinDistance(c->position(9.0), c->position(1.0), 0.0);
}

TEST(Presets, RejectBadInput) {
  test::expectCurveErrorContaining([] { makeCircle(Vec3(0.0), 0.0); }, "radius", "positive");
  test::expectCurveErrorContaining([] { makeCircle(Vec3(0.0), -1.0); }, "radius", "got -1");
  test::expectCurveErrorContaining([] { makeCircle(Vec3(0.0), 1.0, Vec3(0.0)); }, "normal", "non-zero");
  test::expectCurveErrorContaining([] { makeHelix(Vec3(0.0), 1.0, 0.1, 0.0); }, "turns", "positive");
  test::expectCurveErrorContaining([] { makeHelix(Vec3(0.0), std::nan(""), 0.1, 1.0); }, "radius", "positive");
  test::expectCurveErrorContaining([] { makeHelix(Vec3(0.0), 1.0, INFINITY, 1.0); }, "pitch", "finite");
  test::expectCurveErrorContaining([] { makeSpiral(2.0, 2.0); }, "t1", "t0 < t1");
}

}  // namespace
}  // namespace ct
