#include "curves/conversion.h"

#include "curves/analysis.h"
#include "curves/check.h"
#include "curves/lagrange_curve.h"
#include "curves/piecewise_bezier_curve.h"
#include "curves/presets.h"
#include "curves/splines.h"
#include "curves/trajectories.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace ct {
namespace {

/// Cubic Bernstein sum, written out independently of the library.
Vec3 cubicAt(const std::array<Vec3, 4>& p, double u) {
  const double v = 1.0 - u;
  return v * v * v * p[0] + 3 * v * v * u * p[1] + 3 * v * u * u * p[2] + u * u * u * p[3];
}

/// Second derivative of a cubic segment with respect to the global t.
Vec3 cubicSecondDerivative(const CubicSegment& s, double u) {
  const double h = s.t1 - s.t0;
  return 6.0 * ((1 - u) * (s.p[2] - 2.0 * s.p[1] + s.p[0]) + u * (s.p[3] - 2.0 * s.p[2] + s.p[1])) /
         (h * h);
}

std::vector<Vec3> randomPoints(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::vector<Vec3> pts;
  for (int i = 0; i < n; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
  return pts;
}

/// The segments tile the domain in order.
void expectTiling(const Curve& c, const CubicConversion& conv) {
  ASSERT_FALSE(conv.segments.empty());
  EXPECT_EQ(conv.segments.front().t0, c.domain().lo);
  EXPECT_EQ(conv.segments.back().t1, c.domain().hi);
  for (std::size_t i = 0; i + 1 < conv.segments.size(); ++i) {
    EXPECT_EQ(conv.segments[i].t1, conv.segments[i + 1].t0);
    EXPECT_LT(conv.segments[i].t0, conv.segments[i].t1);
  }
}

/// Independent measurement: `perSegment` samples in every segment, the true curve
/// against the segment at the same parameter. This bounds the distance from every
/// sampled true point to the converted curve from above.
double measuredDeviation(const Curve& c, const CubicConversion& conv, int perSegment) {
  double dev = 0.0;
  for (const CubicSegment& s : conv.segments) {
    for (int i = 0; i <= perSegment; ++i) {
      const double u = static_cast<double>(i) / perSegment;
      const double t = s.t0 + (s.t1 - s.t0) * u;
      const Vec3 truth = c.evaluate(t, i == perSegment ? Side::Left : Side::Right).p;
      dev = std::max(dev, glm::length(truth - cubicAt(s.p, u)));
    }
  }
  return dev;
}

/// Second, geometric check: for true points on a global uniform grid, the distance to
/// the converted curve. Each segment's nearest sample is refined by a ternary search
/// around it, in every segment that comes close (the nearest point may lie just past a
/// segment's end, in its neighbour).
double pointToCurveDeviation(const Curve& c, const CubicConversion& conv, int truthSamples,
                             int segSamples) {
  double dev = 0.0;
  const Interval dom = c.domain();
  std::vector<double> segBest(conv.segments.size());
  std::vector<int> segJ(conv.segments.size());
  for (int i = 0; i <= truthSamples; ++i) {
    const Vec3 p = c.position(dom.lo + dom.length() * i / truthSamples);
    double sampleBest = INFINITY;
    for (std::size_t s = 0; s < conv.segments.size(); ++s) {
      segBest[s] = INFINITY;
      for (int j = 0; j <= segSamples; ++j) {
        const double d = glm::length(p - cubicAt(conv.segments[s].p, double(j) / segSamples));
        if (d < segBest[s]) {
          segBest[s] = d;
          segJ[s] = j;
        }
      }
      sampleBest = std::min(sampleBest, segBest[s]);
    }
    double best = sampleBest;
    for (std::size_t s = 0; s < conv.segments.size(); ++s) {
      if (segBest[s] > 2.0 * sampleBest + 1e-12) continue;
      double lo = std::max(0.0, double(segJ[s] - 1) / segSamples);
      double hi = std::min(1.0, double(segJ[s] + 1) / segSamples);
      const auto& q = conv.segments[s].p;
      for (int it = 0; it < 100; ++it) {
        const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
        if (glm::length(p - cubicAt(q, m1)) < glm::length(p - cubicAt(q, m2))) {
          hi = m2;
        } else {
          lo = m1;
        }
      }
      best = std::min(best, glm::length(p - cubicAt(q, 0.5 * (lo + hi))));
    }
    dev = std::max(dev, best);
  }
  return dev;
}

TEST(Conversion, ExactForPiecesOfDegreeAtMostThree) {
  std::mt19937 rng(11);
  std::vector<std::unique_ptr<Curve>> curves;
  curves.push_back(makeBezier(randomPoints(rng, 5), 1));
  curves.push_back(makeBezier(randomPoints(rng, 7), 2));
  curves.push_back(makeBezier(randomPoints(rng, 10), 3));
  curves.push_back(makeHermite({0, 0, 0}, {1, 2, 0}, {3, 0, 1}, {0, -2, 1}));
  curves.push_back(makeBallistic({0, 1, 0}, {2, 8, 0}, {0, -9.81, 0}, 1.6));
  curves.push_back(makeCubicSpline(randomPoints(rng, 6), {0.0, 0.1, 0.35, 0.5, 0.9, 1.0}));
  curves.push_back(makeQuadraticSpline(randomPoints(rng, 5), {0.0, 0.25, 0.5, 0.75, 1.0}));
  curves.push_back(makeLinearSpline(randomPoints(rng, 4), {0.0, 0.3, 0.4, 1.0}));
  for (const auto& c : curves) {
    const CubicConversion conv = toCubicBeziers(*c, 1e-3);
    SCOPED_TRACE(std::string(c->kind()));
    EXPECT_TRUE(conv.exact);
    EXPECT_EQ(conv.segments.size(), c->bezierPieces().size());
    expectTiling(*c, conv);
    EXPECT_LE(conv.maxError, 1e-12);
    EXPECT_LE(measuredDeviation(*c, conv, 200), 1e-12);
  }
}

TEST(Conversion, LinearPieceBecomesEvenlySpacedCubic) {
  const Vec3 a(1, 2, 3), b(4, -2, 3);
  const CubicConversion conv = toCubicBeziers(*makeBezier({a, b}));
  ASSERT_EQ(conv.segments.size(), 1u);
  const auto& p = conv.segments[0].p;
  EXPECT_LE(glm::length(p[1] - (a + (b - a) / 3.0)), 1e-15);
  EXPECT_LE(glm::length(p[2] - (a + 2.0 * (b - a) / 3.0)), 1e-15);
}

struct ApproxCase {
  std::unique_ptr<Curve> curve;
  const char* name;
};

std::vector<ApproxCase> approximatedCurves() {
  std::mt19937 rng(5);
  std::vector<ApproxCase> cases;
  cases.push_back({makeBezier(randomPoints(rng, 7)), "degree-6 bezier"});
  std::vector<double> params{0.0, 0.15, 0.3, 0.5, 0.62, 0.8, 1.0};
  cases.push_back({std::make_unique<LagrangeCurve>(randomPoints(rng, 7), params), "degree-6 lagrange"});
  cases.push_back({makeCircle(Vec3(1.0, 0.0, -1.0), 2.0, Vec3(0.2, 1.0, 0.4)), "circle"});
  cases.push_back({makeHelix(Vec3(0.0), 1.0, 0.4, 2.5), "helix"});
  cases.push_back({std::make_unique<DragTrajectory>(Vec3(0.0), Vec3(3, 10, 1), Vec3(0, -9.81, 0), 0.9, 2.0),
                   "drag"});
  return cases;
}

TEST(Conversion, ApproximationStaysWithinTolerance) {
  for (const auto& [curve, name] : approximatedCurves()) {
    const double diag = glm::length(curveBounds(*curve).diagonal());
    for (double rel : {1e-2, 1e-4, 1e-7}) {
      const double tol = rel * diag;
      SCOPED_TRACE(std::string(name) + " tol " + std::to_string(tol));
      const CubicConversion conv = toCubicBeziers(*curve, tol);
      EXPECT_FALSE(conv.exact);
      expectTiling(*curve, conv);
      const double dev = measuredDeviation(*curve, conv, 400);
      EXPECT_LE(dev, tol);
      EXPECT_LE(conv.maxError, tol);
      // The reported error is what the conversion achieved, not just the target.
      EXPECT_LE(dev, 1.02 * conv.maxError);
      EXPECT_GE(dev, 0.5 * conv.maxError);
      EXPECT_LE(pointToCurveDeviation(*curve, conv, 400, 50), tol);
    }
  }
}

TEST(Conversion, SmallerToleranceGivesMoreSegments) {
  for (const auto& [curve, name] : approximatedCurves()) {
    const double diag = glm::length(curveBounds(*curve).diagonal());
    const std::size_t coarse = toCubicBeziers(*curve, 1e-2 * diag).segments.size();
    const std::size_t fine = toCubicBeziers(*curve, 1e-6 * diag).segments.size();
    EXPECT_LT(coarse, fine) << name;
  }
}

TEST(Conversion, DefaultToleranceIsOneTenThousandthOfTheDiagonal) {
  for (const auto& [curve, name] : approximatedCurves()) {
    const double diag = glm::length(curveBounds(*curve).diagonal());
    const CubicConversion conv = toCubicBeziers(*curve);
    EXPECT_LE(conv.maxError, 1e-4 * diag) << name;
    EXPECT_LE(measuredDeviation(*curve, conv, 300), 1e-4 * diag) << name;
    // It really uses that tolerance, not a much finer one.
    EXPECT_EQ(conv.segments.size(), toCubicBeziers(*curve, 1e-4 * diag).segments.size()) << name;
  }
}

TEST(Conversion, SplineFitOfAnalyticCurvesIsC2) {
  const auto circle = makeCircle(Vec3(0.0), 1.5);
  const CubicConversion conv = toCubicBeziers(*circle, 1e-6);
  ASSERT_GT(conv.segments.size(), 2u);
  for (std::size_t i = 0; i + 1 < conv.segments.size(); ++i) {
    const CubicSegment& a = conv.segments[i];
    const CubicSegment& b = conv.segments[i + 1];
    EXPECT_LE(glm::length(a.p[3] - b.p[0]), 1e-14);
    const Vec3 da = 3.0 * (a.p[3] - a.p[2]) / (a.t1 - a.t0);
    const Vec3 db = 3.0 * (b.p[1] - b.p[0]) / (b.t1 - b.t0);
    EXPECT_LE(glm::length(da - db), 1e-10 * glm::length(da));
    const Vec3 aa = cubicSecondDerivative(a, 1.0), ab = cubicSecondDerivative(b, 0.0);
    EXPECT_LE(glm::length(aa - ab), 1e-8 * glm::length(aa)) << "joint " << i;
  }
  // The ends carry the curve's own tangents (clamped spline).
  const Vec3 d0 = 3.0 * (conv.segments[0].p[1] - conv.segments[0].p[0]) / conv.segments[0].t1;
  EXPECT_LE(glm::length(d0 - circle->evaluate(0.0).d1), 1e-12);
}

TEST(Conversion, UnreachableToleranceStopsAndReportsTheAchievedError) {
  // 1e-300 is far below double rounding: the conversion must still end, with a
  // bounded number of segments, and report an honest (non-zero, tiny) error.
  for (const auto& [curve, name] : approximatedCurves()) {
    const CubicConversion conv = toCubicBeziers(*curve, 1e-300);
    EXPECT_LT(conv.segments.size(), 100000u) << name;
    EXPECT_GT(conv.maxError, 1e-300) << name;
    EXPECT_LT(conv.maxError, 1e-12) << name;
    EXPECT_LE(measuredDeviation(*curve, conv, 50), 2.0 * conv.maxError + 1e-15) << name;
  }
}

TEST(Conversion, RejectsNonFiniteTolerance) {
  const auto c = makeCircle(Vec3(0.0), 1.0);
  try {
    toCubicBeziers(*c, std::nan(""));
    ADD_FAILURE() << "no CurveError";
  } catch (const CurveError& e) {
    EXPECT_EQ(e.input(), "tolerance");
    EXPECT_NE(std::string(e.what()).find("finite"), std::string::npos);
  }
  EXPECT_THROW(toPolyline(*c, INFINITY), CurveError);
}

/// Every dense sample lies within tol of the chord of the polyline interval holding it.
double chordDeviation(const Curve& c, const Polyline& line, int samples) {
  double dev = 0.0;
  const Interval dom = c.domain();
  for (int i = 0; i <= samples; ++i) {
    const double t = dom.lo + dom.length() * i / samples;
    const auto it = std::upper_bound(line.params.begin(), line.params.end(), t);
    std::size_t k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - line.params.begin(), 1)) - 1;
    k = std::min(k, line.points.size() - 2);
    const Vec3 a = line.points[k], b = line.points[k + 1], p = c.position(t);
    const double s = std::clamp(glm::dot(p - a, b - a) / glm::dot(b - a, b - a), 0.0, 1.0);
    dev = std::max(dev, glm::length(p - (a + s * (b - a))));
  }
  return dev;
}

TEST(Conversion, PolylineHoldsChordTolerance) {
  std::mt19937 rng(17);
  std::vector<std::unique_ptr<Curve>> curves;
  curves.push_back(makeBezier(randomPoints(rng, 10), 3));
  curves.push_back(makeBezier(randomPoints(rng, 8)));
  curves.push_back(makeCircle(Vec3(0.0), 1.0));
  curves.push_back(makeHelix(Vec3(0.0), 1.0, 0.3, 4.0));
  for (const auto& c : curves) {
    SCOPED_TRACE(std::string(c->kind()));
    std::size_t previous = 0;
    for (double tol : {1e-2, 1e-3, 1e-5}) {
      const Polyline line = toPolyline(*c, tol);
      ASSERT_EQ(line.points.size(), line.params.size());
      ASSERT_GE(line.points.size(), 2u);
      EXPECT_EQ(line.params.front(), c->domain().lo);
      EXPECT_EQ(line.params.back(), c->domain().hi);
      EXPECT_TRUE(std::is_sorted(line.params.begin(), line.params.end()));
      for (std::size_t i = 0; i < line.points.size(); ++i) {
        EXPECT_LE(glm::length(line.points[i] - c->position(line.params[i])), 1e-12);
      }
      EXPECT_LE(chordDeviation(*c, line, 50000), tol);
      EXPECT_GT(line.points.size(), previous);
      previous = line.points.size();
    }
  }
}

TEST(Conversion, PolylineOfALinearSplineIsItsPoints) {
  const std::vector<Vec3> pts{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {2, 1, 1}};
  const Polyline line = toPolyline(*makeLinearSpline(pts, {0.0, 0.2, 0.5, 1.0}), 1e-6);
  ASSERT_EQ(line.points.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_LE(glm::length(line.points[i] - pts[i]), 1e-15);
}

}  // namespace
}  // namespace ct
