// Analytic ray queries against the Embree scene: tube distances, normals,
// widths, the across coordinate, the curve parameter of hits, flat ribbons,
// caps, overlays, objects, warnings and thread-count independence.

#include "curves/bspline_curve.h"
#include "curves/catmull_rom.h"
#include "curves/lagrange_curve.h"
#include "curves/piecewise_bezier_curve.h"
#include "geometry/curve_lowering.h"
#include "geometry/embree_scene.h"
#include "geometry_test_support.h"
#include "scene/scene_parser.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

namespace ct {
namespace {

using test::build;
using test::curveDesc;
using test::ray;
using test::sceneWith;
using Shape = CurveDesc::Shape;

std::vector<CurveDesc> one(CurveDesc d) {
  std::vector<CurveDesc> v;
  v.push_back(std::move(d));
  return v;
}

TEST(EmbreeScene, RoundTubeDistanceNormalWidthAndAcross) {
  const double r = 0.1, d = 5.0;
  auto built = build(sceneWith(one(curveDesc(test::straightBezier(), r))));
  for (double y : {0.0, 0.03, -0.05, 0.08, 0.098}) {
    SurfaceHit hit;
    ASSERT_TRUE(built.scene->intersect(ray({0.2f, static_cast<float>(y), static_cast<float>(d)}, {0, 0, -1}), hit))
        << "offset " << y;
    const double z = std::sqrt(r * r - y * y);  // circle of radius r around the x axis
    EXPECT_NEAR(hit.distance, d - z, 2e-5) << "offset " << y;
    EXPECT_NEAR(hit.geometricNormal.y, y / r, 2e-4);
    EXPECT_NEAR(hit.geometricNormal.z, z / r, 2e-4);
    EXPECT_NEAR(hit.geometricNormal.x, 0.0, 1e-5);
    EXPECT_NEAR(hit.across, y / r, 2e-4);
    EXPECT_NEAR(hit.curveParam, 0.6, 1e-5);  // x = 2 t - 1
    EXPECT_NEAR(hit.radius, r, 1e-6);
    EXPECT_EQ(hit.kind, SurfaceHit::Kind::Curve);
    EXPECT_EQ(hit.curveIndex, 0u);
    EXPECT_NEAR(std::abs(hit.tangent.x), 1.0, 1e-6);
  }
  SurfaceHit hit;
  EXPECT_TRUE(built.scene->intersect(ray({0.2f, 0.098f, 5.0f}, {0, 0, -1}), hit));
  EXPECT_FALSE(built.scene->intersect(ray({0.2f, 0.102f, 5.0f}, {0, 0, -1}), hit));
  EXPECT_FALSE(built.scene->intersect(ray({0.2f, -0.102f, 5.0f}, {0, 0, -1}), hit));
  EXPECT_FALSE(built.scene->occluded(ray({0.2f, 0.102f, 5.0f}, {0, 0, -1})));
  EXPECT_TRUE(built.scene->occluded(ray({0.2f, 0.05f, 5.0f}, {0, 0, -1})));
}

TEST(EmbreeScene, TaperedTubeIsAConeWithTiltedNormal) {
  // Radius 0.05 at x = -1 to 0.25 at x = 1: the swept circles form a cone of slope 0.1.
  CurveDesc c = curveDesc(test::straightBezier(), 0.0);
  c.radius = {RadiusSpec::Kind::Taper, {0.05, 0.25}};
  auto built = build(sceneWith(one(std::move(c))));
  for (double x : {-0.5, 0.0, 0.7}) {
    SurfaceHit hit;
    ASSERT_TRUE(built.scene->intersect(ray({static_cast<float>(x), 0.0f, 5.0f}, {0, 0, -1}), hit));
    const double rx = 0.05 + 0.1 * (x + 1.0);
    EXPECT_NEAR(hit.distance, 5.0 - rx, 3e-5);
    const Vec3 want = glm::normalize(Vec3(-0.1, 0.0, 1.0));
    EXPECT_NEAR(glm::length(Vec3(hit.geometricNormal) - want), 0.0, 1e-3);
    EXPECT_NEAR(hit.radius, rx, 1e-5);
  }
}

/// Shoots at a straight tube along x whose parameterisation is non-linear and
/// compares the reported t with the t solving x(t) = x0 for the true curve.
void expectCurveParamMatches(CurveDesc c, const std::function<double(double)>& xOfT, double tolerance) {
  const Interval dom = c.curve->domain();
  auto built = build(sceneWith(one(std::move(c))));
  for (double x0 : {-0.83, -0.4, 0.05, 0.37, 0.91}) {
    SurfaceHit hit;
    ASSERT_TRUE(built.scene->intersect(ray({static_cast<float>(x0), 0.02f, 4.0f}, {0, 0, -1}), hit));
    const double t = test::bisect([&](double s) { return xOfT(s) - x0; }, dom.lo, dom.hi);
    EXPECT_NEAR(hit.curveParam, t, tolerance) << "x0 = " << x0;
    EXPECT_NEAR(hit.position.x, x0, 1e-5);
  }
}

TEST(EmbreeScene, EmbreeSurfaceIsTheDrawnSweepForEveryBasis) {
  // The hit data is rebuilt from our own evaluation of the drawn segments; this only
  // holds if Embree draws the very same curve: its hit point o + t d must lie on our
  // swept surface (the rebuilt position) for every native basis.
  std::vector<std::unique_ptr<Curve>> curves;
  const std::vector<Vec3> pts{{-1, 0, 0}, {-0.5, 0.4, 0.1}, {0, -0.2, 0.3}, {0.5, 0.3, -0.1}, {1, 0, 0.2}};
  curves.push_back(std::make_unique<BSplineCurve>(pts, 3, makeKnots(KnotKind::Uniform, pts.size(), 3)));
  curves.push_back(makeCatmullRom(pts, 0.0));
  curves.push_back(makeHermite(Vec3(-1, 0, 0), Vec3(1, 0.2, 0), Vec3(1, 1.5, 0), Vec3(2, -1, 0.5)));
  curves.push_back(makeBezier(pts, 4));  // degree 4: converted
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const auto& c : curves) {
    SCOPED_TRACE(std::string(c->kind()));
    CurveDesc d = curveDesc(c->clone(), 0.04);
    d.radius = {RadiusSpec::Kind::Taper, {0.03, 0.06}};
    auto built = build(sceneWith(one(std::move(d))));
    int hits = 0;
    for (int i = 0; i < 400; ++i) {
      const Interval dom = c->domain();
      const Vec3f target(glm::vec3(c->position(dom.lo + dom.length() * (0.05 + 0.9 * u(rng)))));
      const Vec3f from = target + 3.0f * glm::normalize(Vec3f(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5));
      SurfaceHit hit;
      const Ray r = ray(from, target - from);
      if (!built.scene->intersect(r, hit) || hit.kind != SurfaceHit::Kind::Curve || hit.curveParam <= dom.lo ||
          hit.curveParam >= dom.hi) {
        continue;  // (caps are checked elsewhere)
      }
      ++hits;
      const Vec3f x = r.origin + hit.distance * r.direction;
      EXPECT_LT(glm::length(x - hit.position), 2e-5f) << "ray " << i;
      // And the normal is perpendicular to the tube up to the taper's tilt.
      EXPECT_LT(std::abs(glm::dot(hit.geometricNormal, hit.tangent)), 0.1f);
      EXPECT_NEAR(glm::length(hit.geometricNormal), 1.0f, 1e-5f);
    }
    EXPECT_GT(hits, 300);
  }
}

TEST(EmbreeScene, EmptySceneHitsNothing) {
  auto built = build(sceneWith({}));
  SurfaceHit hit;
  EXPECT_FALSE(built.scene->intersect(ray({0, 0, 5}, {0, 0, -1}), hit));
  EXPECT_FALSE(built.scene->occluded(ray({0, 0, 5}, {0, 0, -1})));
  EXPECT_TRUE(built.scene->bounds().empty());
  EXPECT_EQ(built.scene->stats().curveSegments, 0u);
}

TEST(EmbreeScene, CurveParamOfNativeBezierHits) {
  // x(t) = -(1-t)^3 - 2.4 (1-t)^2 t + 1.5 (1-t) t^2 + t^3 (Bernstein form typed in).
  auto xOfT = [](double t) {
    const double s = 1.0 - t;
    return -s * s * s + 3.0 * s * s * t * -0.8 + 3.0 * s * t * t * 0.5 + t * t * t;
  };
  CurveDesc c = curveDesc(test::straightBezier(-0.8, 0.5), 0.05);
  ASSERT_EQ(nativeKind(*c.curve), NativeKind::Bezier);
  expectCurveParamMatches(std::move(c), xOfT, 1e-5);
}

TEST(EmbreeScene, CurveParamOfNativeBSplineHits) {
  // Uniform cubic B-spline with points x_i on the x axis; x(t) from the de Boor
  // recurrence of the curve library (a different algorithm than the drawn basis).
  const std::vector<Vec3> pts{{-1.4, 0, 0}, {-1, 0, 0}, {-0.7, 0, 0}, {0.1, 0, 0}, {0.4, 0, 0}, {1, 0, 0}, {1.5, 0, 0}};
  auto knots = makeKnots(KnotKind::Uniform, pts.size(), 3);
  auto curve = std::make_unique<BSplineCurve>(pts, 3, knots);
  const BSplineCurve ref = *curve;
  CurveDesc c = curveDesc(std::move(curve), 0.05);
  ASSERT_EQ(nativeKind(*c.curve), NativeKind::BSpline);
  expectCurveParamMatches(std::move(c), [&](double t) { return ref.deBoor(t).x; }, 1e-5);
}

TEST(EmbreeScene, CurveParamOfConvertedLagrangeHits) {
  // Degree 4 (not native, converted within tolerance); x(t) by the Lagrange basis
  // product formula typed in here.
  const std::vector<double> ts{0.0, 0.2, 0.5, 0.8, 1.0};
  const std::vector<double> xs{-1.0, -0.5, 0.1, 0.55, 1.0};
  std::vector<Vec3> pts;
  for (double x : xs) pts.emplace_back(x, 0.0, 0.0);
  auto xOfT = [&](double t) {
    double sum = 0.0;
    for (std::size_t i = 0; i < ts.size(); ++i) {
      double l = 1.0;
      for (std::size_t j = 0; j < ts.size(); ++j) {
        if (j != i) l *= (t - ts[j]) / (ts[i] - ts[j]);
      }
      sum += xs[i] * l;
    }
    return sum;
  };
  CurveDesc c = curveDesc(std::make_unique<LagrangeCurve>(pts, ts), 0.05);
  ASSERT_EQ(nativeKind(*c.curve), NativeKind::None);
  c.tolerance = 1e-6;
  expectCurveParamMatches(std::move(c), xOfT, 1e-5);
}

TEST(EmbreeScene, FlatCurveWidthAndAcross) {
  const double r = 0.05;
  auto built = build(sceneWith(one(curveDesc(test::straightBezier(), r, Shape::Flat))));
  SurfaceHit hit;
  for (double y : {-0.049, -0.02, 0.0, 0.03, 0.049}) {
    ASSERT_TRUE(built.scene->intersect(ray({-0.3f, static_cast<float>(y), 3.0f}, {0, 0, -1}), hit));
    EXPECT_NEAR(hit.distance, 3.0, 1e-5);  // the ribbon lies in the plane through the axis
    EXPECT_NEAR(hit.across, y / r, 1e-4);
    EXPECT_NEAR(hit.geometricNormal.z, 1.0, 1e-6);  // facing the ray
    // The shading normal is that of the tube the ribbon stands for.
    EXPECT_NEAR(hit.shadingNormal.y, y / r, 1e-4);
    EXPECT_NEAR(hit.curveParam, 0.35, 1e-5);
  }
  EXPECT_FALSE(built.scene->intersect(ray({-0.3f, 0.051f, 3.0f}, {0, 0, -1}), hit));
  EXPECT_FALSE(built.scene->intersect(ray({-0.3f, -0.051f, 3.0f}, {0, 0, -1}), hit));
}

/// Largest |hit distance - (d - z(x0))| over rays at -z onto a flat ribbon bulging towards them.
double flatProfileError(int imageHeight) {
  // x(t), z(t) of the Bezier (-1,0,0) (-0.3,0,1.2) (0.3,0,1.2) (1,0,0), typed in.
  auto bern = [](double t, double a, double b, double c, double d) {
    const double s = 1.0 - t;
    return s * s * s * a + 3 * s * s * t * b + 3 * s * t * t * c + t * t * t * d;
  };
  SceneDesc desc = sceneWith(one(curveDesc(
      makeBezier({{-1, 0, 0}, {-0.3, 0, 1.2}, {0.3, 0, 1.2}, {1, 0, 0}}), 0.01, Shape::Flat)));
  desc.camera = test::orthoCamera(3.0);
  GeometryOptions opt;
  opt.imageHeight = imageHeight;
  auto built = build(desc, opt);
  double worst = 0.0;
  for (int i = 0; i <= 200; ++i) {
    const double x0 = -0.95 + 1.9 * i / 200.0;
    const double t = test::bisect([&](double s) { return bern(s, -1, -0.3, 0.3, 1) - x0; }, 0.0, 1.0);
    const double z = bern(t, 0, 1.2, 1.2, 0);
    SurfaceHit hit;
    if (!built.scene->intersect(ray({static_cast<float>(x0), 0.0f, 5.0f}, {0, 0, -1}), hit)) return 1e9;
    worst = std::max(worst, std::abs(hit.distance - (5.0 - z)));
  }
  return worst;
}

TEST(EmbreeScene, FlatCurveTessellationLeavesNoFacets) {
  // 2048 pixels over a view height of 3: a quarter pixel is 3.7e-4 (measured along
  // the ray, which is steeper than the curve's normal near its ends: allow 2x).
  const double fine = flatProfileError(2048);
  EXPECT_LT(fine, 2.0 * 3.7e-4);
  // The measurement sees facets when there are few quads (Embree's default of 4
  // deviates by up to 0.06 here, its maximum of 16 by 3.5e-3): a coarse image gets
  // a coarse rate.
  EXPECT_GT(flatProfileError(16), 5.0 * fine);
}

TEST(EmbreeScene, RoundTubeEndCapsAreHemispheres) {
  const double r = 0.1;
  for (bool caps : {true, false}) {
    CurveDesc c = curveDesc(test::straightBezier(), r);
    c.endCaps = caps;
    auto built = build(sceneWith(one(std::move(c))));
    for (double y : {0.0, 0.05}) {
      SurfaceHit hit;
      const bool got = built.scene->intersect(ray({-5.0f, static_cast<float>(y), 0.0f}, {1, 0, 0}), hit);
      if (!caps) {
        EXPECT_FALSE(got) << "open tube: a ray parallel to the axis passes through";
        continue;
      }
      ASSERT_TRUE(got);
      const double xcap = std::sqrt(r * r - y * y);  // sphere of radius r around (-1, 0, 0)
      EXPECT_NEAR(hit.distance, 4.0 - xcap, 1e-5);
      EXPECT_NEAR(hit.geometricNormal.x, -xcap / r, 1e-4);
      EXPECT_EQ(hit.kind, SurfaceHit::Kind::Curve);
      EXPECT_DOUBLE_EQ(hit.curveParam, 0.0);
      // The same cap from the far end: t = 1.
      ASSERT_TRUE(built.scene->intersect(ray({5.0f, static_cast<float>(y), 0.0f}, {-1, 0, 0}), hit));
      EXPECT_NEAR(hit.distance, 4.0 - xcap, 1e-5);
      EXPECT_DOUBLE_EQ(hit.curveParam, 1.0);
    }
    // The hemisphere's inner half is not there: a ray from inside the tube near the
    // end, heading for the tube wall, hits the wall and not the sphere.
    SurfaceHit hit;
    ASSERT_TRUE(built.scene->intersect(ray({-0.97f, 0.0f, 0.0f}, {0, 0, 1}), hit));
    EXPECT_NEAR(hit.distance, r, 1e-5);
  }
}

TEST(EmbreeScene, KinkJointIsFilledBySphere) {
  // Two straight pieces meeting at a right angle at the origin.
  auto c = makeBezier({{-1, 0, 0}, {-2.0 / 3, 0, 0}, {-1.0 / 3, 0, 0}, {0, 0, 0}, {0, 1.0 / 3, 0},
                       {0, 2.0 / 3, 0}, {0, 1, 0}},
                      3);
  const double r = 0.1;
  auto built = build(sceneWith(one(curveDesc(std::move(c), r))));
  // Along the outer diagonal towards the corner: without a joint sphere this ray
  // would meet neither tube's swept circles at distance d - r.
  const Vec3f dir = glm::normalize(Vec3f(-1, 1, 0));
  SurfaceHit hit;
  ASSERT_TRUE(built.scene->intersect(ray(-3.0f * dir, dir), hit));
  EXPECT_NEAR(hit.distance, 3.0 - r, 1e-5);
  EXPECT_NEAR(glm::dot(hit.geometricNormal, -dir), 1.0f, 1e-4f);
  EXPECT_NEAR(hit.curveParam, 0.5, 1e-12);
}

TEST(EmbreeScene, RibbonFacesItsUpVector) {
  CurveDesc c = curveDesc(makeBezier({{-1, 0, 0}, {-0.3, 0.3, 0}, {0.3, -0.3, 0}, {1, 0, 0}}), 0.05, Shape::Ribbon);
  c.ribbonUp = Vec3(0, 0, 1);
  auto built = build(sceneWith(one(std::move(c))));
  SurfaceHit hit;
  // At x = 0 the curve passes through the origin with tangent ~ (1, 0.., 0): the
  // ribbon spans +-0.05 across it in the x-y plane.
  ASSERT_TRUE(built.scene->intersect(ray({0.0f, 0.0f, 2.0f}, {0, 0, -1}), hit));
  EXPECT_NEAR(hit.distance, 2.0, 1e-5);
  EXPECT_NEAR(hit.geometricNormal.z, 1.0, 1e-4);
  ASSERT_TRUE(built.scene->intersect(ray({0.0f, 0.0f, -2.0f}, {0, 0, 1}), hit));
  EXPECT_NEAR(hit.geometricNormal.z, -1.0, 1e-4);  // two-sided: faces the ray
  // Edge-on from the side it is (almost) invisible, unlike a flat curve.
  EXPECT_FALSE(built.scene->intersect(ray({0.0f, -2.0f, 0.03f}, {0, 1, 0}), hit));
}

TEST(EmbreeScene, PolylineShapeIsARoundLinearTubeWithCaps) {
  CurveDesc c = curveDesc(test::straightBezier(), 0.1, Shape::Polyline);
  auto built = build(sceneWith(one(std::move(c))));
  SurfaceHit hit;
  ASSERT_TRUE(built.scene->intersect(ray({0.3f, 0.05f, 5.0f}, {0, 0, -1}), hit));
  EXPECT_NEAR(hit.distance, 5.0 - std::sqrt(0.01 - 0.0025), 2e-5);
  EXPECT_NEAR(hit.across, 0.5, 1e-4);
  EXPECT_NEAR(hit.curveParam, 0.65, 1e-5);
  // Both ends are closed by Embree's spheres. (Rays exactly parallel to a linear
  // segment's axis are missed by Embree's round linear intersector: aim obliquely.)
  for (float end : {-1.0f, 1.0f}) {
    const Vec3f dir = glm::normalize(Vec3f(-end, 0.0f, -1.0f));
    ASSERT_TRUE(built.scene->intersect(ray(Vec3f(end, 0.0f, 0.0f) - 3.0f * dir, dir), hit));
    EXPECT_NEAR(hit.distance, 3.0 - 0.1, 2e-5);
    EXPECT_NEAR(glm::dot(hit.geometricNormal, -dir), 1.0f, 1e-4f);
  }
}

TEST(EmbreeScene, OverlaySpheresSitOnTheControlPoints) {
  const std::vector<Vec3> pts{{-1, 0, 0}, {-0.4, 0.8, 0}, {0.5, -0.7, 0}, {1, 0.2, 0}};
  CurveDesc c = curveDesc(makeBezier(pts), 0.02);
  c.overlay.enabled = true;
  c.overlay.material = -1;
  auto built = build(sceneWith(one(std::move(c))));
  const double pointRadius = 2.5 * 0.02;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    SurfaceHit hit;
    const Vec3f o(glm::vec3(pts[i]) + glm::vec3(0.01f, 0.0f, 3.0f));
    ASSERT_TRUE(built.scene->intersect(ray(o, {0, 0, -1}), hit)) << "point " << i;
    EXPECT_EQ(hit.kind, SurfaceHit::Kind::Overlay);
    EXPECT_EQ(hit.material, -1);
    EXPECT_NEAR(hit.distance, 3.0 - std::sqrt(pointRadius * pointRadius - 1e-4), 1e-5);
    EXPECT_DOUBLE_EQ(hit.curveParam, i / 3.0);  // Greville abscissae of a cubic Bezier
  }
  // The control polygon: midway between points 2 and 3, 0.19 away from the curve.
  SurfaceHit hit;
  const Vec3f mid(glm::vec3(0.5 * (pts[2] + pts[3])));
  ASSERT_TRUE(built.scene->intersect(ray(mid + Vec3f(0, 0, 3), {0, 0, -1}), hit));
  EXPECT_EQ(hit.kind, SurfaceHit::Kind::Overlay);
  EXPECT_NEAR(hit.distance, 3.0 - 0.4 * 0.02, 1e-5);
}

TEST(EmbreeScene, VelocityArrowHeadIsACone) {
  CurveDesc c = curveDesc(test::straightBezier(), 0.02);
  c.overlay.enabled = true;
  c.overlay.points = false;
  c.overlay.polygon = false;
  c.overlay.velocityAt = {0.5};
  c.overlay.arrowScale = 2.0;  // |s| = 2: the arrow is 4 long, from (0, 0, 0) to (4, 0, 0)
  auto built = build(sceneWith(one(std::move(c))));
  SurfaceHit hit;
  // Along the axis from +x, just off it: the cone's tip (radius grows 0.02 / 0.064 per unit).
  ASSERT_TRUE(built.scene->intersect(ray({6.0f, 0.0f, 0.0001f}, {-1, 0, 0}), hit));
  EXPECT_NEAR(hit.distance, 2.0 + 0.0001 * 0.064 / 0.02, 1e-4);
  EXPECT_EQ(hit.kind, SurfaceHit::Kind::Overlay);
  EXPECT_DOUBLE_EQ(hit.curveParam, 0.5);
}

TEST(EmbreeScene, ObjectsSphereQuadAndMesh) {
  SceneDesc desc = sceneWith({});
  ObjectDesc s;
  s.type = ObjectDesc::Type::Sphere;
  s.center = Vec3(0, 0, -3);
  s.radius = 0.5;
  s.material = 0;
  desc.objects.push_back(s);
  ObjectDesc q;
  q.type = ObjectDesc::Type::Quad;
  q.corner = Vec3(-2, -1, -2);
  q.edge1 = Vec3(4, 0, 0);
  q.edge2 = Vec3(0, 0, 4);
  desc.objects.push_back(q);
  ObjectDesc m;
  m.type = ObjectDesc::Type::Mesh;
  m.vertices = {{3, 0, 0}, {5, 0, 0}, {3, 2, 0}};
  m.triangles = {{0, 1, 2}};
  desc.objects.push_back(m);
  auto built = build(desc);
  SurfaceHit hit;
  ASSERT_TRUE(built.scene->intersect(ray({0.3f, 0.0f, 5.0f}, {0, 0, -1}), hit));
  EXPECT_EQ(hit.kind, SurfaceHit::Kind::Object);
  EXPECT_EQ(hit.objectIndex, 0u);
  EXPECT_NEAR(hit.distance, 8.0 - std::sqrt(0.25 - 0.09), 1e-5);
  EXPECT_NEAR(hit.geometricNormal.x, 0.6, 1e-5);
  ASSERT_TRUE(built.scene->intersect(ray({1.0f, 3.0f, 0.0f}, {0, -1, 0}), hit));
  EXPECT_EQ(hit.objectIndex, 1u);
  EXPECT_NEAR(hit.distance, 4.0, 1e-6);
  EXPECT_NEAR(hit.geometricNormal.y, 1.0, 1e-6);  // facing the ray
  ASSERT_TRUE(built.scene->intersect(ray({1.0f, -3.0f, 0.0f}, {0, 1, 0}), hit));
  EXPECT_NEAR(hit.geometricNormal.y, -1.0, 1e-6);
  ASSERT_TRUE(built.scene->intersect(ray({3.5f, 0.5f, -1.0f}, {0, 0, 1}), hit));
  EXPECT_EQ(hit.objectIndex, 2u);
  EXPECT_NEAR(hit.distance, 1.0, 1e-6);
  EXPECT_NEAR(hit.position.x, 3.5, 1e-6);
  EXPECT_FALSE(built.scene->intersect(ray({4.5f, 1.5f, -1.0f}, {0, 0, 1}), hit));  // outside the triangle
  const Aabb b = built.scene->bounds();
  EXPECT_TRUE(b.contains(Vec3(5, 2, 0), 1e-4) && b.contains(Vec3(-2, -1, -3.5), 1e-4));
}

TEST(EmbreeScene, RadiusWarningFiresOnceForTheThickCurveAndNamesIt) {
  std::vector<CurveDesc> curves;
  // A tight arc: curvature radius ~0.3 in the middle; radius 0.3 is far too thick.
  curves.push_back(curveDesc(makeBezier({{-0.5, 0, 0}, {-0.5, 0.6, 0}, {0.5, 0.6, 0}, {0.5, 0, 0}}), 0.3,
                             Shape::Round, "fat_arc"));
  curves.push_back(curveDesc(makeBezier({{-0.5, 1, 0}, {-0.5, 1.6, 0}, {0.5, 1.6, 0}, {0.5, 1, 0}}), 0.01,
                             Shape::Round, "thin_arc"));
  // Flat curves are not limited by the curvature.
  curves.push_back(curveDesc(makeBezier({{-0.5, 2, 0}, {-0.5, 2.6, 0}, {0.5, 2.6, 0}, {0.5, 2, 0}}), 0.3,
                             Shape::Flat, "fat_flat"));
  auto built = build(sceneWith(std::move(curves)));
  ASSERT_EQ(built.warnings.size(), 1u);
  EXPECT_NE(built.warnings[0].find("fat_arc"), std::string::npos) << built.warnings[0];
  EXPECT_NE(built.warnings[0].find("radius of curvature"), std::string::npos) << built.warnings[0];
}

TEST(EmbreeScene, ManyCurvesOfMixedKindsKeepTheirIndicesCapsAndWarningsInOrder) {
  // 1000 curves, several build blocks: plain straight tubes (merged through the staging
  // blocks), every tenth with an overlay that draws nothing (not plain: built one by one),
  // and every 97th a fat arc far behind that warns. Whole and split, 1 and 2 threads.
  auto scene = [](double piecesPerRay) {
    std::vector<CurveDesc> curves;
    for (int k = 0; k < 1000; ++k) {
      const double y = 0.02 * k;
      CurveDesc c = k % 97 == 5
                        ? curveDesc(makeBezier({{-0.5, y, -10}, {-0.5, y + 0.6, -10}, {0.5, y + 0.6, -10}, {0.5, y, -10}}),
                                    0.3, Shape::Round, "fat_" + std::to_string(k))
                        : curveDesc(makeBezier({{-1, y, 0}, {-1.0 / 3, y, 0}, {1.0 / 3, y, 0}, {1, y, 0}}), 0.005);
      if (k % 10 == 0) {  // fat_490 too: its warning comes from another pass than its neighbours
        c.overlay.enabled = true;
        c.overlay.points = false;
        c.overlay.polygon = false;
      }
      curves.push_back(std::move(c));
    }
    SceneDesc desc = sceneWith(std::move(curves));
    desc.film.width = desc.film.height = 8;
    desc.film.spp = 1;
    desc.geometry.splitPiecesPerRay = piecesPerRay;
    return desc;
  };
  for (double perRay : {0.15, 0.0}) {  // 64 x 3 rays pay for no piece; 0: no budget
    const SceneDesc desc = scene(perRay);
    for (int threads : {1, 2}) {
      const auto built = build(desc, geometryOptionsFor(desc, threads));
      const std::size_t straight = 1000 - 11;
      // Split: 2 / (16 x 0.005) = 25 pieces, at most 16, per tube; 180 / 30 = 6 per arc.
      EXPECT_EQ(built.scene->stats().tracedSegments, perRay > 0.0 ? 1000u : 6u * 11u + 16u * straight);
      std::vector<std::string> expected;
      for (int k = 5; k < 1000; k += 97) expected.push_back("fat_" + std::to_string(k));
      ASSERT_EQ(built.warnings.size(), expected.size());
      for (std::size_t w = 0; w < expected.size(); ++w) {
        EXPECT_NE(built.warnings[w].find("'" + expected[w] + "'"), std::string::npos) << built.warnings[w];
      }
      for (int k = 0; k < 1000; ++k) {
        if (k % 97 == 5) continue;
        const float y = 0.02f * static_cast<float>(k);
        SurfaceHit hit;
        ASSERT_TRUE(built.scene->intersect(ray({0.3f, y, 5.0f}, {0, 0, -1}), hit)) << k;
        EXPECT_EQ(hit.curveIndex, static_cast<std::uint32_t>(k));
        EXPECT_NEAR(hit.distance, 5.0 - 0.005, 1e-5);
        EXPECT_NEAR(hit.curveParam, 0.65, 1e-4);  // x = 0.3 on the evenly spaced straight Bezier
        // Past the end of the tube only its cap is there.
        ASSERT_TRUE(built.scene->intersect(ray({1.003f, y, 5.0f}, {0, 0, -1}), hit)) << k;
        EXPECT_EQ(hit.curveIndex, static_cast<std::uint32_t>(k));
        EXPECT_DOUBLE_EQ(hit.curveParam, 1.0);
      }
    }
  }
}

TEST(EmbreeScene, BadInputThrowsNamingTheCurve) {
  CurveDesc c = curveDesc(test::straightBezier(), 0.1, Shape::Round, "broken");
  c.radius = {RadiusSpec::Kind::Taper, {0.1}};
  try {
    (void)build(sceneWith(one(std::move(c))));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("broken"), std::string::npos) << e.what();
  }
}

/// Many strands, spheres and a ground quad, with random rays through them.
SceneDesc strandScene() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<CurveDesc> curves;
  for (int i = 0; i < 300; ++i) {
    const Vec3 base(u(rng), 0.0, u(rng));
    std::vector<Vec3> pts{base};
    for (int k = 1; k < 7; ++k) pts.push_back(pts.back() + Vec3(0.1 * u(rng), 0.15, 0.1 * u(rng)));
    const auto shape = i % 3 == 0 ? Shape::Flat : (i % 3 == 1 ? Shape::Round : Shape::Ribbon);
    std::string name = "strand";
    name += std::to_string(i);
    if (i % 2 == 0) {
      curves.push_back(curveDesc(makeBezier(pts, 3), 0.01, shape, name));
    } else {
      auto knots = makeKnots(KnotKind::Uniform, pts.size(), 3);
      curves.push_back(curveDesc(std::make_unique<BSplineCurve>(pts, 3, knots), 0.01, shape, name));
    }
  }
  SceneDesc desc = sceneWith(std::move(curves));
  ObjectDesc ground;
  ground.type = ObjectDesc::Type::Quad;
  ground.corner = Vec3(-2, 0, -2);
  ground.edge1 = Vec3(4, 0, 0);
  ground.edge2 = Vec3(0, 0, 4);
  desc.objects.push_back(ground);
  return desc;
}

TEST(EmbreeScene, HitsDoNotDependOnTheThreadCount) {
  const SceneDesc desc = strandScene();
  GeometryOptions one, many;
  one.threads = 1;
  many.threads = 0;
  auto a = build(desc, one);
  auto b = build(desc, many);
  EXPECT_EQ(a.scene->stats().curveSegments, b.scene->stats().curveSegments);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3f o(2.5f * u(rng), 0.5f + u(rng), 2.5f * u(rng));
    const Vec3f target(0.8f * u(rng), 0.5f + 0.5f * u(rng), 0.8f * u(rng));
    const Ray r = ray(o, target - o);
    SurfaceHit ha, hb;
    const bool ga = a.scene->intersect(r, ha);
    const bool gb = b.scene->intersect(r, hb);
    ASSERT_EQ(ga, gb) << "ray " << i;
    if (!ga) continue;
    ++hits;
    ASSERT_EQ(ha.geomID, hb.geomID) << "ray " << i;
    ASSERT_EQ(ha.primID, hb.primID) << "ray " << i;
    ASSERT_EQ(ha.distance, hb.distance) << "ray " << i;
    ASSERT_EQ(ha.curveParam, hb.curveParam) << "ray " << i;
    ASSERT_EQ(ha.geometricNormal, hb.geometricNormal) << "ray " << i;
  }
  EXPECT_GT(hits, 2000);
}

TEST(EmbreeScene, StatsCountSegmentsAndIsa) {
  auto built = build(strandScene());
  const BuildStats& s = built.scene->stats();
  EXPECT_GT(s.curveSegments, 300u);
  EXPECT_GT(s.bytes, s.curveSegments * 16);
  EXPECT_FALSE(s.isa.empty());
  EXPECT_GE(s.seconds, 0.0);
}

TEST(EmbreeScene, StaticCurvesOfOneTypeShareAGeometryAndKeepTheirIdentity) {
  // 60 straight tubes along x at y = 0.5 k: round, with every third one flat, three
  // materials in turn, and lengths that make the split give 1 to 4 pieces.
  std::vector<CurveDesc> curves;
  SceneDesc desc;
  const int n = 60;
  for (int k = 0; k < n; ++k) {
    const double half = 0.3 + 0.1 * (k % 7);
    const double y = 0.5 * k;
    CurveDesc c = curveDesc(makeBezier({Vec3(-half, y, 0), Vec3(-half / 3, y, 0), Vec3(half / 3, y, 0), Vec3(half, y, 0)}),
                            0.05, k % 3 == 2 ? Shape::Flat : Shape::Round);
    c.material = k % 3;
    curves.push_back(std::move(c));
  }
  desc = sceneWith(std::move(curves));
  desc.materials.resize(3);
  desc.camera = test::orthoCamera(40.0);
  auto built = build(desc);
  const auto& scene = dynamic_cast<const EmbreeTraceableScene&>(*built.scene);
  // One geometry for the round tubes, and one per tessellation rate among the flat ones.
  std::set<int> rates;
  for (int k = 2; k < n; k += 3) rates.insert(scene.tessellationRate(static_cast<std::size_t>(k)));
  EXPECT_EQ(scene.curveGeometryCount(), 1 + rates.size());
  EXPECT_GT(built.scene->stats().tracedSegments, built.scene->stats().curveSegments);  // some were split
  for (int k = 0; k < n; ++k) {
    const double half = 0.3 + 0.1 * (k % 7);
    for (double x : {-0.9 * half, 0.2 * half, 0.8 * half}) {
      SurfaceHit hit;
      ASSERT_TRUE(built.scene->intersect(ray({static_cast<float>(x), static_cast<float>(0.5 * k), 5.0f}, {0, 0, -1}), hit))
          << "curve " << k << " x " << x;
      EXPECT_EQ(hit.kind, SurfaceHit::Kind::Curve);
      EXPECT_EQ(hit.curveIndex, static_cast<std::uint32_t>(k));
      EXPECT_EQ(hit.material, k % 3);
      // x = half (2 t - 1): the parameter is the tube's own, not a merged buffer's.
      EXPECT_NEAR(hit.curveParam, 0.5 * (x / half + 1.0), 1e-5) << "curve " << k;
      // A round tube's front at z = r; a ray-facing ribbon lies in the plane of its axis.
      EXPECT_NEAR(hit.distance, k % 3 == 2 ? 5.0 : 5.0 - 0.05, 1e-4) << "curve " << k;
    }
  }
}


TEST(EmbreeScene, CoherentBatchesFindTheHitsOfSingleRays) {
  // Packets of 16 (rtcIntersect16) against rtcIntersect1, ray by ray, through scenes with
  // round and flat curves, polylines, control-point overlays (filtered cap spheres),
  // objects and moving curves: the same surfaces, curves and parameters, and distances
  // equal up to rounding. Batches of 1, 5, 16, 37 and 64 rays cover partial packets.
  for (const char* name : {"showcase", "shapes", "motion_throw", "hair"}) {
    const SceneDesc desc = loadScene(std::string(CT_SOURCE_DIR) + "/scenes/" + name + ".json");
    const auto built = build(desc);
    const Aabb box = built.scene->bounds();
    const Vec3 eye = desc.camera.eye;
    std::vector<Ray> rays;
    const int nx = 73, ny = 41;
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const Vec3 target(box.lo.x + (i + 0.5) / nx * (box.hi.x - box.lo.x),
                          box.lo.y + (j + 0.5) / ny * (box.hi.y - box.lo.y), 0.5 * (box.lo.z + box.hi.z));
        Ray r = ray(Vec3f(eye), Vec3f(glm::normalize(target - eye)));
        r.time = static_cast<float>((i * 7 + j * 3) % 11) / 10.0f;
        rays.push_back(r);
      }
    }
    std::size_t hits = 0;
    std::size_t next = 0;
    for (int batch = 0; next < rays.size(); ++batch) {
      const int n = static_cast<int>(std::min<std::size_t>(std::vector<std::size_t>{1, 5, 16, 37, 64}[batch % 5], rays.size() - next));
      std::vector<SurfaceHit> together(static_cast<std::size_t>(n));
      std::unique_ptr<bool[]> found(new bool[static_cast<std::size_t>(n)]);
      built.scene->intersectCoherent(&rays[next], n, together.data(), found.get());
      for (int k = 0; k < n; ++k) {
        const Ray& r = rays[next + static_cast<std::size_t>(k)];
        SurfaceHit alone;
        const bool foundAlone = built.scene->intersect(r, alone);
        ASSERT_EQ(found[static_cast<std::size_t>(k)], foundAlone) << name << " ray " << next + k;
        if (!foundAlone) continue;
        ++hits;
        const SurfaceHit& h = together[static_cast<std::size_t>(k)];
        EXPECT_EQ(h.kind, alone.kind) << name << " ray " << next + k;
        EXPECT_EQ(h.geomID, alone.geomID);
        EXPECT_EQ(h.curveIndex, alone.curveIndex);
        EXPECT_EQ(h.objectIndex, alone.objectIndex);
        EXPECT_EQ(h.material, alone.material);
        EXPECT_EQ(h.time, alone.time);
        EXPECT_NEAR(h.distance, alone.distance, 1e-5 * alone.distance) << name << " ray " << next + k;
        EXPECT_NEAR(h.curveParam, alone.curveParam, 1e-4);
        EXPECT_LT(glm::length(Vec3(h.position) - Vec3(alone.position)), 1e-5 * alone.distance);
      }
      next += static_cast<std::size_t>(n);
    }
    // The grids really hit the scenes (else the comparison would prove nothing).
    EXPECT_GT(hits, rays.size() / 20) << name;
  }
}

}  // namespace
}  // namespace ct
