// The lowering table and the backend-neutral buffers, without Embree: the
// drawn segments must be the curve (checked against the curve library's own
// evaluation), radii must follow the RadiusSpec, frames must not twist.

#include "curves/bspline_curve.h"
#include "curves/catmull_rom.h"
#include "curves/lagrange_curve.h"
#include "curves/piecewise_bezier_curve.h"
#include "curves/presets.h"
#include "geometry/flat_tessellation.h"
#include "geometry/curve_lowering.h"
#include "geometry/overlay_geometry.h"
#include "geometry/radius_profile.h"
#include "geometry/ribbon_frames.h"
#include "geometry_test_support.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>

namespace ct {
namespace {

using test::curveDesc;
using Shape = CurveDesc::Shape;

/// Max distance between the drawn segments and the curve at matched parameters.
double drawnDeviation(const CurveBuffers& b, const Curve& c) {
  double worst = 0.0;
  for (std::size_t s = 0; s < b.segmentCount(); ++s) {
    for (int i = 0; i <= 20; ++i) {
      const double u = i / 20.0;
      const Side side = i == 20 ? Side::Left : Side::Right;
      worst = std::max(worst, glm::length(evaluateSegment(b, s, u).p -
                                          c.evaluate(b.segmentRange[s].at(u), side).p));
    }
  }
  return worst;
}

std::unique_ptr<Curve> uniformBSpline() {
  std::vector<Vec3> pts{{0, 0, 0}, {1, 2, 0}, {2, -1, 1}, {3, 1, 0}, {4, 0, -1}, {5, 2, 1}};
  auto knots = makeKnots(KnotKind::Uniform, pts.size(), 3);
  return std::make_unique<BSplineCurve>(pts, 3, knots);
}

TEST(CurveLowering, TableUsesNativeBasesAndConvertsTheRest) {
  const LoweringRule& a = chooseLowering(Shape::Round, NativeKind::BSpline);
  EXPECT_EQ(a.source, LoweringSource::Native);
  EXPECT_EQ(a.basis, CurveBasis::BSpline);
  EXPECT_EQ(a.style, CurveStyle::Round);
  const LoweringRule& b = chooseLowering(Shape::Round, NativeKind::None);
  EXPECT_EQ(b.source, LoweringSource::CubicBezier);
  EXPECT_EQ(b.basis, CurveBasis::Bezier);
  const LoweringRule& c = chooseLowering(Shape::Ribbon, NativeKind::Hermite);
  EXPECT_EQ(c.source, LoweringSource::CubicBezier);
  EXPECT_EQ(c.style, CurveStyle::NormalOriented);
  const LoweringRule& d = chooseLowering(Shape::Ribbon, NativeKind::Linear);
  EXPECT_EQ(d.basis, CurveBasis::Bezier);
  const LoweringRule& e = chooseLowering(Shape::Polyline, NativeKind::Bezier);
  EXPECT_EQ(e.source, LoweringSource::Polyline);
  EXPECT_EQ(e.basis, CurveBasis::Linear);
  const LoweringRule& f = chooseLowering(Shape::Flat, NativeKind::CatmullRom);
  EXPECT_EQ(f.source, LoweringSource::Native);
  EXPECT_EQ(f.basis, CurveBasis::CatmullRom);
  EXPECT_EQ(f.style, CurveStyle::Flat);
}

TEST(CurveLowering, NativeBezierKeepsControlPointsAndSharesJoints) {
  std::vector<Vec3> pts{{0, 0, 0}, {1, 1, 0}, {2, 1, 0}, {3, 0, 0}, {4, -1, 0}, {5, -1, 1}, {6, 0, 0}};
  const CurveDesc d = curveDesc(makeBezier(pts, 3), 0.05);
  const CurveBuffers b = lowerCurve(d, 0);
  EXPECT_EQ(b.basis, CurveBasis::Bezier);
  EXPECT_EQ(b.source, LoweringSource::Native);
  ASSERT_EQ(b.vertices.size(), pts.size());
  ASSERT_EQ(b.indices, (std::vector<std::uint32_t>{0, 3}));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(Vec3(glm::vec3(b.vertices[i])), Vec3(glm::vec3(pts[i])));
    EXPECT_FLOAT_EQ(b.vertices[i].w, 0.05f);
  }
  EXPECT_DOUBLE_EQ(b.segmentRange[0].t0, 0.0);
  EXPECT_DOUBLE_EQ(b.segmentRange[0].t1, 0.5);
  EXPECT_DOUBLE_EQ(b.segmentRange[1].t1, 1.0);
}

TEST(CurveLowering, DrawnSegmentsEqualTheCurveForEveryNativeBasis) {
  std::vector<std::unique_ptr<Curve>> curves;
  curves.push_back(uniformBSpline());
  curves.push_back(makeCatmullRom({{0, 0, 0}, {1, 2, 0}, {2, -1, 1}, {3, 1, 0}, {4, 0, 0}}, 0.0));
  curves.push_back(makeHermite(Vec3(0, 0, 0), Vec3(2, 1, 0), Vec3(3, 0, 1), Vec3(0, -2, 0)));
  curves.push_back(makeBezier({{0, 0, 0}, {1, 1, 0}, {2, 0, 0}, {3, 1, 1}}, 1));
  for (const auto& c : curves) {
    SCOPED_TRACE(std::string(c->kind()));
    ASSERT_NE(nativeKind(*c), NativeKind::None);
    CurveDesc d = curveDesc(c->clone(), 0.05);
    const CurveBuffers b = lowerCurve(d, 0);
    EXPECT_EQ(b.source, LoweringSource::Native);
    // Float storage of coordinates of size ~5: a few 1e-7 relative.
    EXPECT_LT(drawnDeviation(b, *c), 5e-6);
    // Velocity too: dp/du = (t1 - t0) dp/dt.
    for (std::size_t s = 0; s < b.segmentCount(); ++s) {
      const ParamRange& r = b.segmentRange[s];
      const Vec3 du = evaluateSegment(b, s, 0.4).d1;
      const Vec3 dt = c->evaluate(r.at(0.4)).d1 * (r.t1 - r.t0);
      EXPECT_LT(glm::length(du - dt), 1e-5 * (1.0 + glm::length(dt)));
    }
  }
}

TEST(CurveLowering, TaperIsExactOnBezierBSplineAndCatmullRom) {
  std::vector<std::unique_ptr<Curve>> curves;
  curves.push_back(makeBezier({{0, 0, 0}, {1, 1, 0}, {2, 1, 0}, {3, 0, 0}, {4, -1, 0}, {5, -1, 1}, {6, 0, 0}}, 3));
  curves.push_back(uniformBSpline());
  curves.push_back(makeCatmullRom({{0, 0, 0}, {1, 2, 0}, {2, -1, 1}, {3, 1, 0}, {4, 0, 0}}, 0.0));
  for (const auto& c : curves) {
    SCOPED_TRACE(std::string(c->kind()));
    CurveDesc d = curveDesc(c->clone(), 0.0);
    d.radius.kind = RadiusSpec::Kind::Taper;
    d.radius.values = {0.1, 0.4};
    const CurveBuffers b = lowerCurve(d, 0);
    const Interval dom = c->domain();
    for (std::size_t s = 0; s < b.segmentCount(); ++s) {
      for (double u : {0.0, 0.2, 0.5, 0.9, 1.0}) {
        const double t = b.segmentRange[s].at(u);
        const double want = 0.1 + 0.3 * (t - dom.lo) / dom.length();
        EXPECT_NEAR(evaluateSegment(b, s, u).r, want, 2e-7);
      }
    }
  }
}

TEST(CurveLowering, PerPointRadiiOnABSplineAreItsControlRadii) {
  CurveDesc d = curveDesc(uniformBSpline(), 0.0);
  d.radius.kind = RadiusSpec::Kind::PerPoint;
  d.radius.values = {0.1, 0.2, 0.05, 0.3, 0.15, 0.25};
  const CurveBuffers b = lowerCurve(d, 0);
  ASSERT_EQ(b.basis, CurveBasis::BSpline);
  ASSERT_EQ(b.vertices.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_FLOAT_EQ(b.vertices[i].w, static_cast<float>(d.radius.values[i]));
}

TEST(CurveLowering, PerPointProfileIsPiecewiseLinearOverControlParams) {
  // Lagrange parameters need not be ascending; the profile sorts them.
  const LagrangeCurve c({{0, 0, 0}, {2, 1, 0}, {1, 0.5, 0}}, {0.0, 1.0, 0.4});
  const RadiusProfile r({RadiusSpec::Kind::PerPoint, {0.1, 0.3, 0.5}}, c, "c");
  EXPECT_DOUBLE_EQ(r.at(0.0), 0.1);
  EXPECT_DOUBLE_EQ(r.at(0.4), 0.5);
  EXPECT_DOUBLE_EQ(r.at(1.0), 0.3);
  EXPECT_NEAR(r.at(0.2), 0.3, 1e-15);        // halfway between 0.1 and 0.5
  EXPECT_NEAR(r.at(0.7), 0.4, 1e-15);        // halfway between 0.5 and 0.3
  EXPECT_NEAR(r.derivative(0.7), -0.2 / 0.6, 1e-12);
}

TEST(CurveLowering, BadRadiusNamesTheCurve) {
  CurveDesc d = curveDesc(uniformBSpline(), 0.1, Shape::Round, "strand7");
  d.radius.kind = RadiusSpec::Kind::PerPoint;
  d.radius.values = {0.1, 0.2};
  try {
    (void)lowerCurve(d, 3);
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("strand7"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("6 values"), std::string::npos) << e.what();
  }
  d.radius = {RadiusSpec::Kind::Constant, {-0.5}};
  EXPECT_THROW((void)lowerCurve(d, 3), std::invalid_argument);
}

TEST(CurveLowering, ConvertedLagrangeStaysWithinItsTolerance) {
  const std::vector<Vec3> pts{{0, 0, 0}, {1, 1, 0}, {2, -1, 0.5}, {3, 1, 0}, {4, 0, 1}};
  CurveDesc d = curveDesc(std::make_unique<LagrangeCurve>(pts, std::vector<double>{0, 0.25, 0.5, 0.75, 1}), 0.05);
  d.tolerance = 1e-4;
  const CurveBuffers b = lowerCurve(d, 0);
  EXPECT_EQ(b.source, LoweringSource::CubicBezier);
  EXPECT_EQ(b.basis, CurveBasis::Bezier);
  EXPECT_FALSE(b.exact);
  EXPECT_LE(b.maxError, 1e-4);
  EXPECT_GT(b.segmentCount(), 1u);
  EXPECT_LT(drawnDeviation(b, *d.curve), 1.2e-4);
}

TEST(CurveLowering, PolylineShapeGivesLinkedLinearSegments) {
  CurveDesc d = curveDesc(makeBezier({{0, 0, 0}, {1, 2, 0}, {2, -2, 0}, {3, 0, 0}}), 0.05, Shape::Polyline);
  d.tolerance = 1e-3;
  const CurveBuffers b = lowerCurve(d, 0);
  ASSERT_EQ(b.basis, CurveBasis::Linear);
  EXPECT_EQ(b.style, CurveStyle::Round);
  ASSERT_GT(b.segmentCount(), 4u);
  EXPECT_EQ(b.flags.front(), kNeighborRight);
  EXPECT_EQ(b.flags.back(), kNeighborLeft);
  EXPECT_EQ(b.flags[1], kNeighborLeft | kNeighborRight);
  // Vertices lie on the curve at their parameters; chord midpoints within the tolerance.
  for (std::size_t s = 0; s < b.segmentCount(); ++s) {
    const ParamRange& r = b.segmentRange[s];
    EXPECT_LT(glm::length(evaluateSegment(b, s, 0.0).p - d.curve->position(r.t0)), 1e-5);
    const Vec3 mid = evaluateSegment(b, s, 0.5).p;
    EXPECT_LT(glm::length(mid - d.curve->position(0.5 * (r.t0 + r.t1))), 1.5e-3);
  }
  d.polylineStyle = CurveDesc::PolylineStyle::Cone;
  EXPECT_EQ(lowerCurve(d, 0).style, CurveStyle::Cone);
}

TEST(RibbonFrames, RotationMinimisingFrameDoesNotTwistOnAHelix) {
  // Helix of radius 1 and pitch 2 pi c per turn: torsion tau = c / (1 + c^2).
  const double c = 0.5;
  auto helix = makeHelix(Vec3(0.0), 1.0, 2.0 * 3.14159265358979 * c, 2.0);
  const RotationMinimisingFrame f = rotationMinimisingFrame(*helix, 2000, Vec3(0.0));
  double twist = 0.0, length = 0.0;
  for (std::size_t i = 0; i + 1 < f.params.size(); ++i) {
    const Vec3 t = unitTangent(*helix, f.params[i]);
    const Vec3 r = f.normals[i];
    EXPECT_NEAR(glm::length(r), 1.0, 1e-12);
    EXPECT_NEAR(glm::dot(r, t), 0.0, 1e-12);
    // Rotation of the frame about the tangent, (dr . (t x r)) / ds, at the step's midpoint.
    const Vec3 tm = glm::normalize(t + unitTangent(*helix, f.params[i + 1]));
    const Vec3 rm = glm::normalize(r + f.normals[i + 1]);
    twist += glm::dot(f.normals[i + 1] - r, glm::cross(tm, rm));
    length += glm::length(helix->position(f.params[i + 1]) - helix->position(f.params[i]));
  }
  const double tau = c / (1.0 + c * c);
  EXPECT_LT(std::abs(twist / length), 1e-4 * tau);
  // The Frenet frame would turn at the rate tau: the test can tell them apart.
  EXPECT_GT(tau, 0.1);
}

TEST(RibbonFrames, UpVectorMakesAPlanarRibbonFaceIt) {
  auto c = makeBezier({{0, 0, 0}, {1, 2, 0}, {2, -2, 0}, {3, 0, 0}});
  const std::vector<Vec3> n = ribbonNormals(*c, {0.0, 0.3, 0.7, 1.0}, Vec3(0, 0, 2));
  for (const Vec3& v : n) EXPECT_NEAR(glm::length(v - Vec3(0, 0, 1)), 0.0, 1e-12);
  CurveDesc d = curveDesc(c->clone(), 0.05, Shape::Ribbon);
  d.ribbonUp = Vec3(0, 0, 1);
  const CurveBuffers b = lowerCurve(d, 0);
  ASSERT_EQ(b.style, CurveStyle::NormalOriented);
  ASSERT_EQ(b.normals.size(), b.vertices.size());
  for (const glm::vec4& v : b.normals) EXPECT_FLOAT_EQ(v.z, 1.0f);
}

/// Largest distance between the drawn curve and n equal-u chords per segment.
double measuredChordDeviation(const CurveBuffers& b, int n) {
  double dev = 0.0;
  for (std::size_t seg = 0; seg < b.segmentCount(); ++seg) {
    for (int k = 0; k < n; ++k) {
      const Vec3 a = evaluateSegment(b, seg, static_cast<double>(k) / n).p;
      const Vec3 c = evaluateSegment(b, seg, static_cast<double>(k + 1) / n).p;
      for (int i = 1; i < 50; ++i) {
        const double s = i / 50.0;
        const Vec3 p = evaluateSegment(b, seg, (k + s) / n).p;
        dev = std::max(dev, glm::length(p - (a + s * (c - a))));
      }
    }
  }
  return dev;
}

TEST(FlatTessellation, RateAndSplitsKeepChordsWithinAQuarterPixel) {
  CurveDesc d = curveDesc(makeBezier({{-1, 0, 0}, {-0.3, 1.2, 0}, {0.3, 1.2, 0}, {1, 0, 0}}), 0.02, Shape::Flat);
  const CurveBuffers original = lowerCurve(d, 0);
  const CameraDesc cam = test::orthoCamera(3.0);
  for (int height : {16, 64, 512, 2048, 8192}) {
    CurveBuffers b = original;
    const int n = prepareFlatCurve(b, cam, height);
    EXPECT_GE(n, 1);
    EXPECT_LE(n, kMaxTessellationRate);
    const double dev = measuredChordDeviation(b, n);
    EXPECT_LE(dev, 0.25 * 3.0 / height) << "height " << height << " rate " << n << " segments " << b.segmentCount();
    EXPECT_LE(dev, flatChordDeviation(b, n) + 1e-12);
    // Splitting does not change the drawn curve or its parameterisation.
    EXPECT_LT(drawnDeviation(b, *d.curve), 1e-6);
    EXPECT_DOUBLE_EQ(b.segmentRange.front().t0, 0.0);
    EXPECT_DOUBLE_EQ(b.segmentRange.back().t1, 1.0);
    if (height >= 2048) {
      EXPECT_GT(b.segmentCount(), 1u) << "Embree's 16 quads cannot reach a quarter pixel";
    }
    if (height == 16) {
      EXPECT_EQ(b.segmentCount(), 1u);
    }
  }
  // Embree's default of 4 quads is far off at 2048 pixels: the check can fail.
  EXPECT_GT(measuredChordDeviation(original, 4), 10.0 * 0.25 * 3.0 / 2048);
  // Straight curves need one quad; a perspective camera nearer the curve needs more.
  CurveDesc line = curveDesc(test::straightBezier(), 0.02, Shape::Flat);
  EXPECT_EQ(flatTessellationRate(lowerCurve(line, 0), cam, 2048), 1);
  CameraDesc near, far;
  near.eye = Vec3(0, 0, 4);
  far.eye = Vec3(0, 0, 40);
  EXPECT_GT(flatTessellationRate(original, near, 256), flatTessellationRate(original, far, 256));
}

TEST(FlatTessellation, BezierPieceIsTheSameCurve) {
  const std::array<glm::dvec4, 4> bz{glm::dvec4(0, 0, 0, 0.1), glm::dvec4(1, 2, 0, 0.2), glm::dvec4(3, -1, 1, 0.3),
                                     glm::dvec4(4, 0, 0, 0.1)};
  auto eval = [](const std::array<glm::dvec4, 4>& b, double u) {
    const double v = 1.0 - u;
    return v * v * v * b[0] + 3 * v * v * u * b[1] + 3 * v * u * u * b[2] + u * u * u * b[3];
  };
  const auto piece = bezierPiece(bz, 0.3, 0.7);
  for (double s : {0.0, 0.25, 0.5, 1.0}) {
    EXPECT_LT(glm::length(eval(piece, s) - eval(bz, 0.3 + 0.4 * s)), 1e-14);
  }
}

TEST(Overlay, PointsPolygonAndVelocityArrow) {
  const std::vector<Vec3> pts{{0, 0, 0}, {1, 2, 0}, {3, 2, 0}, {4, 0, 0}};
  CurveDesc d = curveDesc(makeBezier(pts), 0.1);
  d.overlay.enabled = true;
  d.overlay.velocityAt = {0.5};
  d.overlay.arrowScale = 0.5;
  OverlayGeometry og;
  appendOverlay(d, 2, 0.1, og);
  ASSERT_EQ(og.spheres.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(og.spheres[i].center, pts[i]);
    EXPECT_DOUBLE_EQ(og.spheres[i].radius, 0.25);
    EXPECT_EQ(og.spheres[i].curveIndex, 2u);
  }
  ASSERT_EQ(og.chains.size(), 2u);  // the polygon and the arrow shaft
  EXPECT_EQ(og.chains[0].points, pts);
  EXPECT_DOUBLE_EQ(og.chains[0].radius, 0.04);
  // s(1/2) of a cubic Bezier = 3/4 (b1 - b0) + 3/2 (b2 - b1) + 3/4 (b3 - b2) = (4.5, 0, 0);
  // p(1/2) = (b0 + 3 b1 + 3 b2 + b3) / 8 = (2, 1.5, 0).
  ASSERT_EQ(og.cones.size(), 1u);
  EXPECT_LT(glm::length(og.chains[1].points[0] - Vec3(2, 1.5, 0)), 1e-12);
  EXPECT_LT(glm::length(og.cones[0].tip - Vec3(2 + 0.5 * 4.5, 1.5, 0)), 1e-12);
  EXPECT_DOUBLE_EQ(og.cones[0].param, 0.5);
  d.overlay.enabled = false;
  OverlayGeometry none;
  appendOverlay(d, 2, 0.1, none);
  EXPECT_TRUE(none.spheres.empty() && none.chains.empty() && none.cones.empty());
}

TEST(CurveBuffers, FootOnBezierFindsThePerpendicularsFootWithItsEvaluation) {
  // Points placed at a known distance along a normal of a bent cubic: the foot must be
  // found to 1e-9 in u from a start 0.03 off (as a chord's or Embree's u is), and the
  // evaluation handed back must be the curve's at the u handed back, bit for bit.
  const std::array<glm::dvec4, 4> bz{glm::dvec4(0.0, 0.0, 0.0, 0.01), glm::dvec4(0.3, 0.4, 0.1, 0.012),
                                     glm::dvec4(0.7, 0.5, -0.2, 0.008), glm::dvec4(1.0, 0.1, 0.0, 0.01)};
  int checked = 0;
  for (double uStar = 0.05; uStar < 0.96; uStar += 0.05) {
    const SegmentPoint at = evaluateBezierSegment(bz, uStar);
    const Vec3 t = glm::normalize(at.d1);
    const Vec3 n1 = glm::normalize(glm::cross(t, Vec3(0.0, 0.0, 1.0)));
    const Vec3 n2 = glm::cross(t, n1);
    for (double angle : {0.0, 1.3, 2.9, 4.4}) {
      const Vec3 x = at.p + 0.01 * (std::cos(angle) * n1 + std::sin(angle) * n2);
      for (double start : {uStar - 0.03, uStar + 0.03}) {
        const BezierFoot foot = footOnBezier(bz, x, start);
        EXPECT_NEAR(foot.u, uStar, 1e-9) << "u* " << uStar << " angle " << angle << " start " << start;
        const SegmentPoint there = evaluateBezierSegment(bz, foot.u);
        EXPECT_EQ(foot.point.p, there.p);
        EXPECT_EQ(foot.point.d1, there.d1);
        EXPECT_EQ(foot.point.d2, there.d2);
        EXPECT_EQ(foot.point.r, there.r);
        EXPECT_EQ(foot.point.dr, there.dr);
        EXPECT_EQ(projectOntoBezier(bz, x, start), foot.u);
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 19 * 4 * 2);
  // Beyond an end the foot is the end itself.
  const SegmentPoint end = evaluateBezierSegment(bz, 1.0);
  const BezierFoot past = footOnBezier(bz, end.p + 0.05 * glm::normalize(end.d1), 0.9);
  EXPECT_EQ(past.u, 1.0);
  EXPECT_EQ(past.point.p, end.p);
  EXPECT_EQ(footOnBezier(bz, Vec3(-0.1, -0.1, 0.0), 0.2).u, 0.0);
}

}  // namespace
}  // namespace ct
