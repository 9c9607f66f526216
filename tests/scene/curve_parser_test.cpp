// Each curve type of the scene format parsed and compared with the direct
// curve-library call (and, where there is one, a closed form).

#include "scene_test_support.h"

#include "curves/bspline_curve.h"
#include "curves/catmull_rom.h"
#include "curves/lagrange_curve.h"
#include "curves/parameterization.h"
#include "curves/piecewise_bezier_curve.h"
#include "curves/polynomial_curve.h"
#include "curves/presets.h"
#include "curves/splines.h"
#include "curves/trajectories.h"

#include <cmath>
#include <numbers>

namespace {

ct::SceneDesc parseCurves(const std::string& curves) {
  return ct::parseScene("{\"curves\": [" + curves + "]}", "scene.json");
}

std::unique_ptr<ct::Curve> parseOne(const std::string& curve) {
  ct::SceneDesc s = parseCurves(curve);
  EXPECT_EQ(s.curves.size(), 1u);
  return std::move(s.curves.at(0).curve);
}

void expectNear(const ct::Vec3& a, const ct::Vec3& b, double tol, const std::string& what) {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(a.z, b.z, tol) << what;
}

/// Same kind, domain, positions and first two derivatives on a grid.
void expectSameCurve(const ct::Curve& parsed, const ct::Curve& direct, double tol = 1e-12) {
  EXPECT_EQ(parsed.kind(), direct.kind());
  EXPECT_DOUBLE_EQ(parsed.domain().lo, direct.domain().lo);
  EXPECT_DOUBLE_EQ(parsed.domain().hi, direct.domain().hi);
  const ct::Interval d = direct.domain();
  for (int k = 0; k <= 64; ++k) {
    const double t = d.lo + d.length() * k / 64.0;
    const ct::CurveDerivs a = parsed.evaluate(t), b = direct.evaluate(t);
    expectNear(a.p, b.p, tol, "position at t=" + std::to_string(t));
    expectNear(a.d1, b.d1, tol * 10, "velocity at t=" + std::to_string(t));
    expectNear(a.d2, b.d2, tol * 100, "acceleration at t=" + std::to_string(t));
  }
}

using ct::Vec3;

}  // namespace

TEST(CurveParser, PolynomialRowsArePerDimensionLowestPowerFirst) {
  auto c = parseOne(R"({"type": "polynomial", "coefficients": [[1, 2, 3], [4, 5, 6]]})");
  for (double t : {0.0, 0.3, 1.0}) {
    // Closed form: x = 1 + 2t + 3t^2, y = 4 + 5t + 6t^2, z = 0.
    expectNear(c->position(t), Vec3(1 + 2 * t + 3 * t * t, 4 + 5 * t + 6 * t * t, 0.0), 1e-13, "p");
  }
  expectSameCurve(*c, ct::PolynomialCurve({Vec3(1, 4, 0), Vec3(2, 5, 0), Vec3(3, 6, 0)}));
}

TEST(CurveParser, PolynomialRowLengthsMustMatch) {
  const ct::SceneError e = ct::test::parseError(
      R"({"curves": [{"type": "polynomial", "coefficients": [[0, 1], [0, 0, 1]]}]})");
  EXPECT_EQ(e.loc().path, "/curves/0/coefficients/1");
}

TEST(CurveParser, PolynomialDomain) {
  auto c = parseOne(
      R"({"type": "polynomial", "coefficients": [[0, 1, 0], [0, 0, 1], [2, 0, 0]], "domain": [-1, 2]})");
  EXPECT_DOUBLE_EQ(c->domain().lo, -1.0);
  EXPECT_DOUBLE_EQ(c->domain().hi, 2.0);
  expectNear(c->position(-0.5), Vec3(-0.5, 0.25, 2.0), 1e-14, "p(t) = (t, t^2, 2)");
}

TEST(CurveParser, LagrangeWithParamsAndParameterizations) {
  const std::vector<Vec3> pts = {Vec3(0, 0, 0), Vec3(1, 2, 0), Vec3(3, 1, 0), Vec3(4, 4, 1)};
  expectSameCurve(
      *parseOne(
          R"({"type": "lagrange", "points": [[0,0],[1,2],[3,1],[4,4,1]], "params": [0, 0.2, 0.7, 1.5]})"),
      ct::LagrangeCurve(pts, {0, 0.2, 0.7, 1.5}));
  expectSameCurve(*parseOne(R"({"type": "lagrange", "points": [[0,0],[1,2],[3,1],[4,4,1]]})"),
                  ct::LagrangeCurve(pts, {0, 1.0 / 3, 2.0 / 3, 1}));
  expectSameCurve(
      *parseOne(
          R"({"type": "lagrange", "degree": 3, "points": [[0,0],[1,2],[3,1],[4,4,1]], "parameterization": "chordal"})"),
      ct::LagrangeCurve(pts, ct::parameterize(pts, ct::Parameterization::Chordal)));
  expectSameCurve(
      *parseOne(
          R"({"type": "lagrange", "points": [[0,0],[1,2],[3,1],[4,4,1]], "parameterization": "centripetal"})"),
      ct::LagrangeCurve(pts, ct::parameterize(pts, ct::Parameterization::Centripetal)));
  // Interpolation at the given parameters, independently of the library.
  auto c =
      parseOne(R"({"type": "lagrange", "points": [[0,0],[1,2],[3,1]], "params": [0, 0.25, 1]})");
  expectNear(c->position(0.25), Vec3(1, 2, 0), 1e-14, "through p1");
}

TEST(CurveParser, BezierSingleAndPiecewise) {
  auto c = parseOne(R"({"type": "bezier", "points": [[0,0],[1,2],[3,2],[4,0]]})");
  // Cubic Bernstein closed form.
  for (double t : {0.0, 0.1, 0.5, 0.9, 1.0}) {
    const double u = 1 - t;
    const Vec3 p = u * u * u * Vec3(0, 0, 0) + 3 * u * u * t * Vec3(1, 2, 0) +
                   3 * u * t * t * Vec3(3, 2, 0) + t * t * t * Vec3(4, 0, 0);
    expectNear(c->position(t), p, 1e-14, "bezier");
  }
  const std::vector<Vec3> pts = {Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(2, 0, 0), Vec3(3, -1, 0),
                                 Vec3(4, 0, 0)};
  auto pw =
      parseOne(R"({"type": "bezier", "degree": 2, "points": [[0,0],[1,1],[2,0],[3,-1],[4,0]]})");
  expectSameCurve(*pw, *ct::makeBezier(pts, 2));
  // Piece k of K covers [k/K, (k+1)/K]: the joint point is at t = 0.5.
  expectNear(pw->position(0.5), Vec3(2, 0, 0), 1e-14, "joint");
}

TEST(CurveParser, HermiteFromPointsAndTangents) {
  auto c = parseOne(R"({"type": "hermite", "points": [[0,0],[1,0]], "tangents": [[0,3],[0,-3]]})");
  expectSameCurve(*c, *ct::makeHermite(Vec3(0), Vec3(1, 0, 0), Vec3(0, 3, 0), Vec3(0, -3, 0)));
  expectNear(c->evaluate(0.0).d1, Vec3(0, 3, 0), 1e-13, "s0");
  expectNear(c->evaluate(1.0).d1, Vec3(0, -3, 0), 1e-13, "s1");
  EXPECT_NE(
      ct::test::parseError(
          R"({"curves": [{"type": "hermite", "points": [[0,0],[1,0],[2,0]], "tangents": [[0,1],[0,1]]}]})")
          .detail()
          .find("exactly 2 points [p0, p1], got 3"),
      std::string::npos);
}

TEST(CurveParser, Splines) {
  const std::vector<Vec3> pts = {Vec3(0, 0, 0), Vec3(1, 2, 0), Vec3(3, 1, 0), Vec3(4, 3, 0),
                                 Vec3(6, 0, 0)};
  const std::string p = R"("points": [[0,0],[1,2],[3,1],[4,3],[6,0]])";
  const std::vector<double> uniform = ct::parameterize(pts, ct::Parameterization::Uniform);
  expectSameCurve(*parseOne(R"({"type": "linear_spline", )" + p + "}"),
                  *ct::makeLinearSpline(pts, uniform));
  expectSameCurve(
      *parseOne(R"({"type": "quadratic_spline", "start_derivative": [1, 1], )" + p + "}"),
      *ct::makeQuadraticSpline(pts, uniform, Vec3(1, 1, 0)));
  expectSameCurve(*parseOne(R"({"type": "cubic_spline", )" + p + "}"),
                  *ct::makeCubicSpline(pts, uniform, {}));
  ct::CubicBoundary clamped{ct::SplineBoundary::Clamped, Vec3(1, 0, 0), Vec3(0, -1, 0)};
  expectSameCurve(
      *parseOne(
          R"({"type": "cubic_spline", "boundary": "clamped", "start_derivative": [1,0], "end_derivative": [0,-1], "params": [0, 1, 2, 3, 4], )" +
          p + "}"),
      *ct::makeCubicSpline(pts, {0, 1, 2, 3, 4}, clamped));
  ct::CubicBoundary nak{ct::SplineBoundary::NotAKnot, {}, {}};
  expectSameCurve(
      *parseOne(
          R"({"type": "cubic_spline", "boundary": "not-a-knot", "parameterization": "chordal", )" +
          p + "}"),
      *ct::makeCubicSpline(pts, ct::parameterize(pts, ct::Parameterization::Chordal), nak));
  // closed -> periodic; the return to p0 gets its own parameter.
  std::vector<Vec3> loop = pts;
  loop.push_back(pts[0]);
  ct::CubicBoundary periodic{ct::SplineBoundary::Periodic, {}, {}};
  auto closed = parseOne(R"({"type": "cubic_spline", "closed": true, )" + p + "}");
  expectSameCurve(
      *closed,
      *ct::makeCubicSpline(pts, ct::parameterize(loop, ct::Parameterization::Uniform), periodic));
  expectNear(closed->position(closed->domain().hi), pts[0], 1e-12, "closes");
  expectSameCurve(*parseOne(R"({"type": "cubic_spline", "boundary": "periodic", )" + p + "}"),
                  *closed);
}

TEST(CurveParser, BSplineKnotKinds) {
  const std::vector<Vec3> pts = {Vec3(0, 0, 0), Vec3(1, 2, 0), Vec3(3, 1, 0), Vec3(4, 3, 0),
                                 Vec3(6, 0, 0)};
  const std::string p = R"("points": [[0,0],[1,2],[3,1],[4,3],[6,0]])";
  // Default: clamped cubic.
  auto def = parseOne(R"({"type": "bspline", )" + p + "}");
  expectSameCurve(*def, ct::BSplineCurve(pts, 3, ct::makeKnots(ct::KnotKind::Clamped, 5, 3)));
  expectNear(def->position(0.0), pts.front(), 1e-13, "clamped starts at p0");
  expectNear(def->position(1.0), pts.back(), 1e-13, "clamped ends at pn");
  expectSameCurve(*parseOne(R"({"type": "bspline", "knots": "uniform", "degree": 2, )" + p + "}"),
                  ct::BSplineCurve(pts, 2, ct::makeKnots(ct::KnotKind::Uniform, 5, 2)));
  const std::vector<double> knots = {0, 0, 0, 0.3, 0.5, 1, 1, 1};
  expectSameCurve(
      *parseOne(R"({"type": "bspline", "degree": 2, "knots": [0, 0, 0, 0.3, 0.5, 1, 1, 1], )" + p +
                "}"),
      ct::BSplineCurve(pts, 2, knots));
  expectSameCurve(*parseOne(R"({"type": "bspline", "closed": true, )" + p + "}"),
                  ct::BSplineCurve(pts, 3, {}, true));
  EXPECT_EQ(
      ct::test::parseError(
          R"({"curves": [{"type": "bspline", "closed": true, "knots": "clamped", )" + p + "}]}")
          .loc()
          .path,
      "/curves/0/knots");
}

TEST(CurveParser, CatmullRomAlphaAndParameterizationAlias) {
  const std::vector<Vec3> pts = {Vec3(0, 0, 0), Vec3(1, 2, 0), Vec3(3, 1, 0), Vec3(4, 3, 0)};
  const std::string p = R"("points": [[0,0],[1,2],[3,1],[4,3]])";
  expectSameCurve(*parseOne(R"({"type": "catmull_rom", )" + p + "}"),
                  *ct::makeCatmullRom(pts, 0.5));
  expectSameCurve(*parseOne(R"({"type": "catmull_rom", "alpha": 0, )" + p + "}"),
                  *ct::makeCatmullRom(pts, 0.0));
  expectSameCurve(*parseOne(R"({"type": "catmull_rom", "parameterization": "chordal", )" + p + "}"),
                  *ct::makeCatmullRom(pts, 1.0));
  expectSameCurve(
      *parseOne(R"({"type": "catmull_rom", "parameterization": "uniform", "closed": true, )" + p +
                "}"),
      *ct::makeCatmullRom(pts, 0.0, true));
}

TEST(CurveParser, TrajectoriesAreParameterisedByTime) {
  auto b = parseOne(R"({"type": "ballistic", "p0": [0, 1], "v0": [2, 5], "duration": 1.2})");
  expectSameCurve(*b, *ct::makeBallistic(Vec3(0, 1, 0), Vec3(2, 5, 0), Vec3(0, -9.81, 0), 1.2));
  // Equations of motion with the default gravity.
  const double t = 0.7;
  expectNear(b->position(t), Vec3(2 * t, 1 + 5 * t - 0.5 * 9.81 * t * t, 0), 1e-12, "ballistic");
  EXPECT_DOUBLE_EQ(b->domain().hi, 1.2);
  auto d = parseOne(
      R"({"type": "drag_trajectory", "p0": [0, 0, 0], "v0": [3, 4, 0], "gravity": [0, -10, 0], "drag": 0.5, "duration": 2})");
  expectSameCurve(*d, ct::DragTrajectory(Vec3(0), Vec3(3, 4, 0), Vec3(0, -10, 0), 0.5, 2.0));
  // Closed form p(t) = p0 + (g/k) t + (v0 - g/k)(1 - e^{-kt})/k.
  const Vec3 g(0, -10, 0), v0(3, 4, 0);
  const double k = 0.5;
  expectNear(d->position(t), (g / k) * t + (v0 - g / k) * (1 - std::exp(-k * t)) / k, 1e-9, "drag");
}

TEST(CurveParser, Presets) {
  auto c = parseOne(R"({"type": "circle", "center": [1, 2, 3], "circle_radius": 2})");
  expectSameCurve(*c, *ct::makeCircle(Vec3(1, 2, 3), 2.0));
  expectNear(
      c->position(0.25),
      Vec3(1 + 2 * std::cos(0.5 * std::numbers::pi), 2 + 2 * std::sin(0.5 * std::numbers::pi), 3),
      1e-12, "circle");
  expectSameCurve(*parseOne(R"({"type": "circle", "normal": [0, 1, 0]})"),
                  *ct::makeCircle(Vec3(0), 1.0, Vec3(0, 1, 0)));
  expectSameCurve(*parseOne(R"({"type": "helix", "helix_radius": 0.5, "pitch": 0.2, "turns": 4})"),
                  *ct::makeHelix(Vec3(0), 0.5, 0.2, 4.0));
  auto s = parseOne(R"({"type": "spiral", "domain": [0, 6]})");
  expectSameCurve(*s, *ct::makeSpiral(0, 6));
  expectNear(s->position(2.0), Vec3(2, std::cos(2.0), std::sin(2.0)), 1e-12, "spiral");
  EXPECT_NEAR(parseOne(R"({"type": "spiral"})")->domain().hi, 4 * std::numbers::pi, 1e-15);
}

TEST(CurveParser, RenderKeys) {
  ct::SceneDesc s = ct::parseScene(R"({
    "materials": {"red": {"color": [0.8, 0.1, 0.1]}, "blue": {"color": [0.1, 0.1, 0.8]}},
    "curves": [
      {"type": "bezier", "points": [[0,0],[1,1],[2,0],[3,1]]},
      {"type": "bezier", "name": "tapered", "points": [[0,0],[1,1]], "radius": [0.05, 0.01],
       "shape": "ribbon", "up": [0, 0, 1], "material": "blue", "end_caps": false, "tolerance": 1e-6},
      {"type": "bezier", "points": [[0,0],[1,1],[2,0]], "radius": [0.1, 0.2, 0.3],
       "shape": "polyline", "polyline_style": "cone", "overlay": true},
      {"type": "bezier", "points": [[0,0],[1,1],[2,0]], "radius": 0.25, "shape": "flat",
       "overlay": {"points": false, "velocities": [0, 0.5], "point_radius": 0.1,
                   "line_radius": 0.02, "arrow_scale": 0.5, "material": "red"}}
    ]})",
                                   "scene.json");
  ASSERT_EQ(s.curves.size(), 4u);
  const ct::CurveDesc& a = s.curves[0];
  EXPECT_EQ(a.name, "curve0");
  EXPECT_EQ(a.shape, ct::CurveDesc::Shape::Round);
  EXPECT_EQ(a.radius.kind, ct::RadiusSpec::Kind::Constant);
  EXPECT_EQ(a.radius.values, std::vector<double>{0.02});
  EXPECT_EQ(a.material, 0);
  EXPECT_TRUE(a.endCaps);
  EXPECT_FALSE(a.overlay.enabled);
  EXPECT_EQ(a.loc.path, "/curves/0");
  EXPECT_EQ(a.loc.line, 4);

  const ct::CurveDesc& b = s.curves[1];
  EXPECT_EQ(b.name, "tapered");
  EXPECT_EQ(b.shape, ct::CurveDesc::Shape::Ribbon);
  EXPECT_EQ(b.radius.kind, ct::RadiusSpec::Kind::Taper);
  EXPECT_EQ(b.radius.values, (std::vector<double>{0.05, 0.01}));
  EXPECT_EQ(b.ribbonUp, Vec3(0, 0, 1));
  EXPECT_EQ(s.materials.at(static_cast<std::size_t>(b.material)).name, "blue");
  EXPECT_FALSE(b.endCaps);
  EXPECT_DOUBLE_EQ(b.tolerance, 1e-6);

  const ct::CurveDesc& c = s.curves[2];
  EXPECT_EQ(c.radius.kind, ct::RadiusSpec::Kind::PerPoint);
  EXPECT_EQ(c.shape, ct::CurveDesc::Shape::Polyline);
  EXPECT_EQ(c.polylineStyle, ct::CurveDesc::PolylineStyle::Cone);
  EXPECT_TRUE(c.overlay.enabled);
  EXPECT_TRUE(c.overlay.points);
  EXPECT_TRUE(c.overlay.polygon);
  EXPECT_EQ(c.overlay.material, -1);

  const ct::CurveDesc& d = s.curves[3];
  EXPECT_EQ(d.shape, ct::CurveDesc::Shape::Flat);
  EXPECT_TRUE(d.overlay.enabled);
  EXPECT_FALSE(d.overlay.points);
  EXPECT_EQ(d.overlay.velocityAt, (std::vector<double>{0, 0.5}));
  EXPECT_DOUBLE_EQ(d.overlay.pointRadius, 0.1);
  EXPECT_DOUBLE_EQ(d.overlay.lineRadius, 0.02);
  EXPECT_DOUBLE_EQ(d.overlay.arrowScale, 0.5);
  EXPECT_EQ(s.materials.at(static_cast<std::size_t>(d.overlay.material)).name, "red");
}

TEST(CurveParser, TransformAppliesScaleRotateTranslate) {
  auto c = parseOne(
      R"({"type": "bezier", "points": [[1,0,0],[2,1,0]], "transform": {"scale": 2, "rotate": [0, 0, 90], "translate": [10, 0, 0]}})");
  // (1,0,0) -> scale (2,0,0) -> rotate 90 deg about z (0,2,0) -> translate (10,2,0).
  expectNear(c->position(0.0), Vec3(10, 2, 0), 1e-12, "p0");
  // (2,1,0) -> (4,2,0) -> (-2,4,0) -> (8,4,0).
  expectNear(c->position(1.0), Vec3(8, 4, 0), 1e-12, "p1");
  auto r = parseOne(
      R"({"type": "bezier", "points": [[0,1,0],[0,0,1]], "transform": {"rotate": [90, 0, 0]}})");
  // About x by 90 degrees: y -> z, z -> -y.
  expectNear(r->position(0.0), Vec3(0, 0, 1), 1e-12, "rx y");
  expectNear(r->position(1.0), Vec3(0, -1, 0), 1e-12, "rx z");
}

TEST(CurveParser, TwoDimensionalPointsHaveZeroZ) {
  auto c = parseOne(R"({"type": "linear_spline", "points": [[1,2],[3,4,5]]})");
  expectNear(c->position(0.0), Vec3(1, 2, 0), 0.0, "2D point");
  expectNear(c->position(1.0), Vec3(3, 4, 5), 0.0, "3D point");
}

TEST(CurveParser, BareArrayOfCurvesIsAScene) {
  const ct::SceneDesc s = ct::parseScene(
      R"([{"type": "bezier", "points": [[0,0],[1,1]]}, {"type": "circle"}])", "c.json");
  ASSERT_EQ(s.curves.size(), 2u);
  EXPECT_EQ(s.curves[1].name, "curve1");
  EXPECT_EQ(s.curves[1].loc.path, "/1");
  ASSERT_EQ(s.materials.size(), 1u);
}
