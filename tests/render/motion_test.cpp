// Motion blur and animation: scenes built in code, rendered small and checked
// against the analytic projection of the trajectory (camera.project) and the
// closed-form time a pixel centre spends inside a moving sphere.
#include "render_test_util.h"

#include "curves/catmull_rom.h"
#include "curves/piecewise_bezier_curve.h"
#include "curves/splines.h"
#include "curves/trajectories.h"
#include "geometry/embree_scene.h"
#include "render/camera.h"
#include "scene/scene_time.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <cstring>
#include <memory>

namespace ct {
namespace {

using test::buildAndRender;
using test::orthoScene;

std::shared_ptr<const MotionPath> motionAlong(std::unique_ptr<Curve> curve, Interval time,
                                              MotionOrient orient = MotionOrient::None) {
  MotionSpec s;
  s.range = curve->domain();
  s.time = time;
  s.orient = orient;
  return std::make_shared<const MotionPath>(std::shared_ptr<const Curve>(std::move(curve)), s);
}

ObjectDesc sphereAtOrigin(double radius) {
  ObjectDesc o;
  o.type = ObjectDesc::Type::Sphere;
  o.center = Vec3(0.0);
  o.radius = radius;
  return o;
}

/// Bitwise equality of colour and alpha of two films.
bool sameFilm(const Film& a, const Film& b) {
  if (a.width() != b.width() || a.height() != b.height()) return false;
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) {
      const PixelValue &p = a.at(x, y), &q = b.at(x, y);
      if (std::memcmp(&p.color, &q.color, sizeof p.color) != 0 ||
          std::memcmp(&p.alpha, &q.alpha, sizeof p.alpha) != 0)
        return false;
    }
  }
  return true;
}

constexpr double kRadius = 0.2;
const Vec3 kStart{-2.0, 0.0, 0.0}, kEnd{2.0, 0.0, 0.0};

/// 171 x 41 pixels of 0.05 world units; row 20 is centred on y = 0.
SceneDesc linearStreakScene(int spp) {
  SceneDesc s = orthoScene(171, 41, 2.05, spp);
  s.film.transparent = true;
  s.integrator.type = IntegratorDesc::Type::Debug;
  s.camera.shutter = {0.0, 1.0};
  ObjectDesc o = sphereAtOrigin(kRadius);
  o.motion = motionAlong(makeLinearSpline({kStart, kEnd}, {0.0, 1.0}), {0.0, 1.0});
  s.objects.push_back(o);
  return s;
}

TEST(MotionBlur, LinearStreakSpansTheProjectedStartAndEnd) {
  const SceneDesc s = linearStreakScene(64);
  const RenderResult res = buildAndRender(s);
  const Camera camera(s.camera, s.film.width, s.film.height);
  const double left = camera.project(kStart - Vec3(kRadius, 0, 0))->x;
  const double right = camera.project(kEnd + Vec3(kRadius, 0, 0))->x;
  int first = -1, last = -1;
  for (int x = 0; x < s.film.width; ++x) {
    if (res.film.at(x, 20).alpha > 0.0f) {
      if (first < 0) first = x;
      last = x;
    }
  }
  // Covered pixels: [floor(left), ceil(right) - 1], within one pixel.
  EXPECT_NEAR(first, std::floor(left), 1.0);
  EXPECT_NEAR(last, std::ceil(right) - 1.0, 1.0);
  // Nothing above or below the streak's rows.
  for (int x = 0; x < s.film.width; ++x) {
    EXPECT_EQ(res.film.at(x, 2).alpha, 0.0f);
    EXPECT_EQ(res.film.at(x, 38).alpha, 0.0f);
  }
}

TEST(MotionBlur, CoverageIsTheFractionOfTheShutterThePixelIsInside) {
  // The centre of a pixel on the path is inside the sphere while |c(t) - x| < r: a time
  // fraction 2 r / |end - start| of the shutter (away from the ends). Pixel area: the
  // chord at height y is 2 sqrt(r^2 - y^2); averaged over the row's height h = 0.05,
  // (1/h) int 2 sqrt(r^2 - y^2) dy / L, computed here with the midpoint rule.
  const SceneDesc s = linearStreakScene(256);
  const RenderResult res = buildAndRender(s);
  const double h = 0.05, L = glm::length(kEnd - kStart);
  double expected = 0.0;
  const int n = 1000;
  for (int i = 0; i < n; ++i) {
    const double y = -h / 2 + (i + 0.5) * h / n;
    expected += 2.0 * std::sqrt(kRadius * kRadius - y * y) / L / n;
  }
  double sum = 0.0;
  int count = 0;
  for (int x = 60; x <= 110; ++x, ++count) sum += res.film.at(x, 20).alpha;
  EXPECT_NEAR(sum / count, expected, 0.01);
  EXPECT_NEAR(res.film.at(85, 20).alpha, expected, 0.04);  // the middle pixel alone
}

TEST(MotionBlur, StaticSceneWithShutterRendersIdentically) {
  SceneDesc a = orthoScene(48, 32, 2.0, 8);
  a.integrator.type = IntegratorDesc::Type::Path;
  LightDesc l;
  l.type = LightDesc::Type::Distant;
  l.direction = glm::normalize(Vec3(0.3, 0.5, 1.0));
  a.lights.push_back(l);
  a.objects.push_back(sphereAtOrigin(0.5));
  test::addCurve(a, makeLinearSpline({{-1, -0.6, 0}, {1, 0.6, 0}}, {0.0, 1.0}), 0.05);
  SceneDesc b = orthoScene(48, 32, 2.0, 8);
  b.integrator = a.integrator;
  b.lights = a.lights;
  b.objects = a.objects;
  test::addCurve(b, makeLinearSpline({{-1, -0.6, 0}, {1, 0.6, 0}}, {0.0, 1.0}), 0.05);
  b.camera.shutter = {0.0, 0.5};
  EXPECT_FALSE(samplesTime(b));
  EXPECT_TRUE(sameFilm(buildAndRender(a).film, buildAndRender(b).film));
}

TEST(MotionBlur, BallisticStreakFollowsTheProjectedParabola) {
  const Vec3 p0{-2.5, -1.0, 0.0}, v0{5.0, 5.0, 0.0}, g{0.0, -9.81, 0.0};
  const double duration = 1.0;
  SceneDesc s = orthoScene(160, 100, 4.0, 64);
  s.film.transparent = true;
  s.integrator.type = IntegratorDesc::Type::Debug;
  s.camera.shutter = {0.0, duration};
  ObjectDesc o = sphereAtOrigin(0.1);
  o.motion = motionAlong(makeBallistic(p0, v0, g, duration), {0.0, duration});
  s.objects.push_back(o);
  const RenderResult res = buildAndRender(s);
  const Camera camera(s.camera, s.film.width, s.film.height);
  int checked = 0;
  for (int x = 20; x < 140; x += 7) {
    // Coverage-weighted row of the streak in this column.
    double w = 0.0, wy = 0.0;
    for (int y = 0; y < s.film.height; ++y) {
      const double a = res.film.at(x, y).alpha;
      w += a;
      wy += a * (y + 0.5);
    }
    if (w < 0.01) continue;
    // The parabola at this column's world x: t = (x - p0.x) / v0.x, closed form.
    const double worldX =
        -0.5 * 4.0 * s.film.width / s.film.height + (x + 0.5) * 4.0 / s.film.height;
    const double t = (worldX - p0.x) / v0.x;
    if (t < 0.05 || t > duration - 0.05) continue;
    const Vec3 p = p0 + v0 * t + 0.5 * g * t * t;
    EXPECT_NEAR(wy / w, camera.project(p)->y, 1.0) << "column " << x;
    ++checked;
  }
  EXPECT_GE(checked, 12);
}

TEST(MotionBlur, VelocityOrientationAlignsTheRodWithTheTangent) {
  // A rod along local +x riding a ballistic throw with orient velocity: at ray time
  // s the rod lies along s(t) / |s(t)| through p(t). Rays along -z at p(t) + 0.35 T must hit it
  // (curve parameter 0.85 of the rod from -0.5 to 0.5), rays at p(t) + 0.35 N must miss.
  const Vec3 p0{-2.0, -1.0, 0.0}, v0{4.0, 6.0, 0.0}, g{0.0, -9.81, 0.0};
  const double duration = 1.0;
  SceneDesc s = orthoScene(64, 64, 4.0, 1);
  s.camera.shutter = {0.0, duration};
  test::addCurve(s, makeLinearSpline({{-0.5, 0, 0}, {0.5, 0, 0}}, {0.0, 1.0}), 0.04);
  s.curves[0].motion =
      motionAlong(makeBallistic(p0, v0, g, duration), {0.0, duration}, MotionOrient::Velocity);
  const auto scene = test::build(s);
  for (double t : {0.1, 0.37, 0.61, 0.9}) {
    const Vec3 c = p0 + v0 * t + 0.5 * g * t * t;
    const Vec3 tangent = glm::normalize(v0 + g * t);
    const Vec3 normal(-tangent.y, tangent.x, 0.0);
    auto cast = [&](const Vec3& at, SurfaceHit& hit) {
      Ray r;
      r.origin = Vec3f(at + Vec3(0, 0, 5));
      r.direction = Vec3f(0, 0, -1);
      r.time = static_cast<float>(t / duration);
      return scene->intersect(r, hit);
    };
    SurfaceHit hit;
    ASSERT_TRUE(cast(c + 0.35 * tangent, hit)) << "t " << t;
    EXPECT_EQ(hit.kind, SurfaceHit::Kind::Curve);
    EXPECT_NEAR(hit.curveParam, 0.85, 0.02);
    EXPECT_NEAR(std::abs(glm::dot(Vec3(hit.tangent), tangent)), 1.0, 1e-3);
    EXPECT_NEAR(hit.position.z, 0.04, 2e-3);  // the top of the tube
    EXPECT_EQ(hit.time, static_cast<float>(t / duration));
    EXPECT_FALSE(cast(c + 0.35 * normal, hit)) << "t " << t;
    // A secondary ray keeps the time of its hit.
    ASSERT_TRUE(cast(c, hit));
    EXPECT_EQ(scene->spawnRay(hit, Vec3f(0, 0, 1)).time, static_cast<float>(t / duration));
  }
}

TEST(MotionBlur, ZeroShutterPlacesTheObjectAtTheFramePose) {
  // Frame 6 at 12 fps is t = 0.5: a sphere riding p(t) renders exactly as a static sphere at
  // p(0.5).
  const Vec3 p0{-1.0, -0.5, 0.0}, v0{2.0, 3.0, 0.0}, g{0.0, -9.81, 0.0};
  SceneDesc moving = orthoScene(40, 30, 3.0, 4);
  moving.film.transparent = true;
  moving.animation = {12.0, 6.0};
  ObjectDesc o = sphereAtOrigin(0.3);
  o.motion = motionAlong(makeBallistic(p0, v0, g, 1.0), {0.0, 1.0});
  moving.objects.push_back(o);
  SceneDesc fixed = orthoScene(40, 30, 3.0, 4);
  fixed.film.transparent = true;
  ObjectDesc f = sphereAtOrigin(0.3);
  f.center = o.motion->positionAt(0.5);
  fixed.objects.push_back(f);
  EXPECT_TRUE(sameFilm(buildAndRender(moving).film, buildAndRender(fixed).film));
}

TEST(Animation, CameraOnAPathMatchesAStaticCameraAtThatPoint) {
  // Frame k of a camera flying a Catmull-Rom path equals a render whose camera sits at the
  // path point of frame k, looking at the same point (bit-identical).
  auto makeScene = [] {
    SceneDesc s = orthoScene(48, 32, 2.0, 4);
    s.camera.type = CameraDesc::Type::Perspective;
    s.camera.fov = 45.0;
    s.integrator.type = IntegratorDesc::Type::Debug;
    s.objects.push_back(sphereAtOrigin(0.5));
    test::addCurve(s, makeLinearSpline({{-1, -0.6, 0}, {1, 0.6, 0}}, {0.0, 1.0}), 0.05);
    s.animation.fps = 4.0;
    return s;
  };
  SceneDesc flying = makeScene();
  MotionSpec spec;
  std::shared_ptr<const Curve> path =
      makeCatmullRom({{-3, 0.5, 6}, {0, 1.0, 5}, {3, 0.5, 6}, {4, 0.0, 3}}, 0.5, false);
  spec.range = path->domain();
  spec.time = {0.0, 2.0};
  flying.camera.path = std::make_shared<const MotionPath>(path, spec);
  for (int frame : {0, 3, 8}) {
    flying.animation.frame = frame;
    SceneDesc fixed = makeScene();
    fixed.camera.eye = flying.camera.path->positionAt(frame / 4.0);
    EXPECT_TRUE(sameFilm(buildAndRender(flying).film, buildAndRender(fixed).film))
        << "frame " << frame;
  }
  // Looking along the velocity: the camera's forward is the path's direction of travel.
  flying.camera.look = CameraDesc::Look::Velocity;
  const CameraDesc c = cameraAt(flying.camera, 1.0);
  const Camera cam(c, 48, 32);
  const Vec3 expected =
      glm::normalize(path->evaluate(spec.range.lo + 0.5 * spec.range.length()).d1);
  EXPECT_NEAR(glm::dot(cam.forward(), expected), 1.0, 1e-12);
}

std::size_t motionInstances(const TraceableScene& scene) {
  const auto* embree = dynamic_cast<const EmbreeTraceableScene*>(&scene);
  return embree ? embree->motionInstanceCount() : 0;
}

TEST(MotionBlur, EveryCurveShapeHitsLikeTheStaticCurveShifted) {
  // A curve translated by (1.5 t, 0.5 t, 0) over the shutter: a ray at time t through a point
  // shifted by that amount hits the same curve parameter, with the same normal, at the shifted
  // position, as a ray through the original point hits the static curve (any shape and basis).
  // Both ways of moving curves: a motion of its own (per-vertex time steps), and one shared
  // with a second curve, far outside the rays (one Embree instance moving both).
  const Vec3 shift{1.5, 0.5, 0.0};
  for (const bool shared : {false, true}) {
    struct Shape {
      CurveDesc::Shape shape;
      bool hermite;
    };
    for (const Shape sh :
         {Shape{CurveDesc::Shape::Round, false}, Shape{CurveDesc::Shape::Flat, false},
          Shape{CurveDesc::Shape::Ribbon, false}, Shape{CurveDesc::Shape::Polyline, false},
          Shape{CurveDesc::Shape::Round, true}}) {
      auto curve = [&]() -> std::unique_ptr<Curve> {
        if (sh.hermite) return makeHermite({-1, 0, 0}, {1, 0.2, 0}, {1, 2, 0}, {1, -2, 0});
        return makeLinearSpline({{-1, 0, 0}, {0, 0.4, 0}, {1, 0, 0}}, {0.0, 0.5, 1.0});
      };
      SceneDesc fixed = orthoScene(32, 32, 4.0, 1);
      test::addCurve(fixed, curve(), 0.1, sh.shape);
      if (!sh.hermite && sh.shape != CurveDesc::Shape::Polyline) {
        // A smooth curve for the cubic shapes.
        fixed.curves[0].curve = makeBezier({{-1, 0, 0}, {-0.3, 0.8, 0}, {0.3, -0.8, 0}, {1, 0, 0}});
      }
      SceneDesc moving = orthoScene(32, 32, 4.0, 1);
      test::addCurve(moving, fixed.curves[0].curve->clone(), 0.1, sh.shape);
      moving.camera.shutter = {0.0, 1.0};
      moving.curves[0].motion =
          motionAlong(makeLinearSpline({Vec3(0.0), shift}, {0.0, 1.0}), {0.0, 1.0});
      if (shared) {
        test::addCurve(moving, makeLinearSpline({{-1, 20, 0}, {1, 20, 0}}, {0.0, 1.0}), 0.1, sh.shape);
        moving.curves[1].motion = moving.curves[0].motion;
      }
      const auto a = test::build(fixed), b = test::build(moving);
      EXPECT_EQ(motionInstances(*b), shared ? 1u : 0u);
      int hits = 0, beyondEnds = 0;
      // x from -1.187 to 1.063: past both ends too, where round tubes are closed by their caps.
      for (double px = -1.187; px <= 1.2; px += 0.15) {
        for (double py = -0.487; py <= 0.5; py += 0.05) {  // off the exact tangencies of the grid
          const double t = 0.3 + 0.5 * std::abs(px);
          Ray r0;
          r0.origin = Vec3f(Vec3(px, py, 5.0));
          r0.direction = Vec3f(0, 0, -1);
          Ray r1 = r0;
          r1.origin = Vec3f(Vec3(px, py, 5.0) + t * shift);
          r1.time = static_cast<float>(t);
          SurfaceHit h0, h1;
          const bool f0 = a->intersect(r0, h0), f1 = b->intersect(r1, h1);
          if (f0 != f1) {
            // Grazing the silhouette: float rounding of the moved control points may tip it.
            EXPECT_GT(std::abs(f0 ? h0.across : h1.across), 0.9f)
                << "shape " << static_cast<int>(sh.shape) << " at " << px << " " << py
                << " static hit " << f0;
            continue;
          }
          if (!f0) continue;
          ++hits;
          EXPECT_NEAR(h1.curveParam, h0.curveParam, 2e-4) << "shape " << static_cast<int>(sh.shape);
          EXPECT_NEAR(glm::dot(Vec3(h1.geometricNormal), Vec3(h0.geometricNormal)), 1.0, 1e-4);
          EXPECT_LT(glm::length(Vec3(h1.position) - (Vec3(h0.position) + t * shift)), 1e-4);
          EXPECT_EQ(h1.curveIndex, 0u);
          if (std::abs(h0.position.x) > 1.0 + 1e-3) ++beyondEnds;
        }
      }
      EXPECT_GT(hits, 20) << "shape " << static_cast<int>(sh.shape) << " shared " << shared;
      if (sh.shape == CurveDesc::Shape::Round || sh.shape == CurveDesc::Shape::Polyline) {
        EXPECT_GE(beyondEnds, 4) << "shape " << static_cast<int>(sh.shape) << " shared " << shared;
      }
    }
  }
}

constexpr double kRodRadius = 0.05;

/// Two straight rods of radius kRodRadius from x = -0.5 to 0.5, at y = 0 and y = 0.3 (local),
/// thrown together: one motion, turning with the velocity, shared by both.
SceneDesc thrownRods() {
  SceneDesc s = orthoScene(8, 8, 4.0, 1);
  test::addCurve(s, test::straightLineX(0.5), kRodRadius);
  test::addCurve(s, makeBezier({{-0.5, 0.3, 0}, {-0.2, 0.3, 0}, {0.2, 0.3, 0}, {0.5, 0.3, 0}}), kRodRadius);
  s.curves[0].motion = s.curves[1].motion = motionAlong(
      makeBallistic({-1, -0.5, 0}, {2, 4, 0}, {0, -9.81, 0}, 1.0), {0.0, 1.0}, MotionOrient::Velocity);
  return s;
}

TEST(MotionBlur, SharedTurningMotionHitsTheCurvesAtTheirExactPose) {
  // Two rods (radius r) thrown together, turning with the velocity: one instance moves both.
  // A ray at time t aimed at a point of rod 0 placed by the exact pose must hit rod 0 where
  // the exact pose puts its surface, within the time-step tolerance (1 % of the pair's half
  // diagonal, about 0.006 here), with the normal pointing away from the axis. Rays past the
  // rod's end hit its end cap, a hemisphere the cap filter must test in the local frame.
  constexpr double r = kRodRadius;
  SceneDesc s = thrownRods();
  s.camera.shutter = {0.0, 1.0};
  const auto motion = s.curves[0].motion;
  const auto scene = test::build(s);
  ASSERT_EQ(motionInstances(*scene), 1u);
  const auto* embree = dynamic_cast<const EmbreeTraceableScene*>(scene.get());
  EXPECT_EQ(embree->curveGeometryCount(), 1u);  // both rods in one merged geometry
  constexpr double tol = 0.008;
  int tube = 0, caps = 0;
  for (int k = 0; k < 40; ++k) {
    const double t = (k + 0.5) / 40.0;
    const Pose pose = motion->poseAt(t);
    const glm::dmat3 toLocal = glm::transpose(pose.rotation);
    for (const double x : {-0.4, -0.15, 0.1, 0.35, 0.5 + 0.4 * r}) {
      for (const double y : {-0.5 * r, 0.0, 0.4 * r}) {
        const Vec3 aim = pose.apply(Vec3(x, y, 0.0));
        Ray ray;
        ray.origin = Vec3f(aim + Vec3(0, 0, 5));
        ray.direction = Vec3f(0, 0, -1);
        ray.time = static_cast<float>(t);
        SurfaceHit h;
        ASSERT_TRUE(scene->intersect(ray, h)) << "t " << t << " x " << x << " y " << y;
        EXPECT_EQ(h.curveIndex, 0u);
        const Vec3 local = toLocal * (Vec3(h.position) - pose.position);
        const Vec3 localNormal = toLocal * Vec3(h.geometricNormal);
        if (x > 0.5) {  // past the end: the cap, a hemisphere around the end point
          ++caps;
          EXPECT_NEAR(glm::length(local - Vec3(0.5, 0, 0)), r, tol);
          EXPECT_GT(local.x, 0.5 - tol);
          EXPECT_NEAR(h.curveParam, 1.0, 1e-9);
          EXPECT_GT(glm::dot(localNormal, glm::normalize(local - Vec3(0.5, 0, 0))), 0.98);
          continue;
        }
        ++tube;
        const Vec3 radial(0.0, local.y, local.z);
        EXPECT_NEAR(glm::length(radial), r, tol) << "t " << t << " x " << x;
        EXPECT_NEAR(h.curveParam, local.x + 0.5, tol);
        EXPECT_NEAR(local.x, x, tol + 1e-3);
        EXPECT_GT(glm::dot(localNormal, glm::normalize(radial)), 0.98);
      }
    }
  }
  EXPECT_EQ(tube, 40 * 4 * 3);
  EXPECT_EQ(caps, 40 * 3);
  // From inside rod 0 near its end, along its axis towards the start: the near cap's inner
  // half is no surface (the filter, given the ray in the local frame, drops it), so the ray
  // leaves through the far cap, at local x = -0.5 - r.
  for (int k = 0; k < 10; ++k) {
    const double t = (k + 0.25) / 10.0;
    const Pose pose = motion->poseAt(t);
    Ray ray;
    ray.origin = Vec3f(pose.apply(Vec3(0.5 - 0.3 * r, 0.0, 0.0)));
    ray.direction = Vec3f(pose.rotation * Vec3(-1, 0, 0));
    ray.time = static_cast<float>(t);
    SurfaceHit h;
    ASSERT_TRUE(scene->intersect(ray, h)) << t;
    EXPECT_NEAR(h.curveParam, 0.0, 1e-9) << t;
    const Vec3 local = glm::transpose(pose.rotation) * (Vec3(h.position) - pose.position);
    EXPECT_NEAR(local.x, -0.5 - r, tol) << t;
  }
}

TEST(MotionBlur, SharedMotionWithAZeroShutterAndInPacketsHitsAtTheFramePose) {
  // Frame 6 at 12 fps is t = 0.5 and the shutter is closed: the instance has one transform,
  // the pose at 0.5. Rays aimed at points of the rods placed by that pose hit there, the same
  // one by one (rtcIntersect1) and in coherent packets of 16 (rtcIntersect16).
  constexpr double r = kRodRadius;
  SceneDesc s = thrownRods();
  s.animation = {12.0, 6.0};
  const auto motion = s.curves[0].motion;
  const auto scene = test::build(s);
  ASSERT_EQ(motionInstances(*scene), 1u);
  const Pose pose = motion->poseAt(0.5);
  std::vector<Ray> rays;
  std::vector<std::uint32_t> curveOf;
  for (int c = 0; c < 2; ++c) {
    for (int k = 0; k < 21; ++k) {
      const double x = -0.45 + 0.045 * k, y = 0.3 * c + 0.3 * r * std::sin(k);
      Ray ray;
      ray.origin = Vec3f(pose.apply(Vec3(x, y, 0.0)) + Vec3(0, 0, 5));
      ray.direction = Vec3f(0, 0, -1);
      rays.push_back(ray);
      curveOf.push_back(static_cast<std::uint32_t>(c));
    }
  }
  std::vector<SurfaceHit> packed(rays.size());
  std::unique_ptr<bool[]> found(new bool[rays.size()]);
  scene->intersectCoherent(rays.data(), static_cast<int>(rays.size()), packed.data(), found.get());
  const glm::dmat3 toLocal = glm::transpose(pose.rotation);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    SurfaceHit h;
    ASSERT_TRUE(scene->intersect(rays[i], h)) << i;
    ASSERT_TRUE(found[i]) << i;
    EXPECT_EQ(h.curveIndex, curveOf[i]);
    EXPECT_EQ(packed[i].curveIndex, curveOf[i]);
    EXPECT_NEAR(packed[i].curveParam, h.curveParam, 1e-5);
    EXPECT_LT(glm::length(Vec3(packed[i].position) - Vec3(h.position)), 1e-5);
    const Vec3 local = toLocal * (Vec3(h.position) - pose.position);
    EXPECT_NEAR(std::hypot(local.y - 0.3 * curveOf[i], local.z), r, 1e-4) << i;
    EXPECT_GT(local.z, 0.0);  // the side facing the camera
  }
}

TEST(MotionBlur, DeterministicAcrossThreadCountsAndTiles) {
  SceneDesc s = linearStreakScene(8);
  s.integrator.type = IntegratorDesc::Type::Path;
  LightDesc l;
  l.type = LightDesc::Type::Distant;
  s.lights.push_back(l);
  test::addCurve(s, makeLinearSpline({{-0.5, 0, 0}, {0.5, 0, 0}}, {0.0, 1.0}), 0.05);
  s.curves[0].motion = motionAlong(makeBallistic({-2, -0.5, 0}, {4, 4, 0}, {0, -9.81, 0}, 1.0),
                                   {0.0, 1.0}, MotionOrient::Velocity);
  // A motion of its own, then shared with a second curve (one instance moves both).
  for (const bool shared : {false, true}) {
    if (shared) {
      test::addCurve(s, makeLinearSpline({{-0.5, 0.2, 0}, {0.5, 0.3, 0}}, {0.0, 1.0}), 0.05);
      s.curves[1].motion = s.curves[0].motion;
    }
    const auto scene = test::build(s);
    EXPECT_EQ(motionInstances(*scene), shared ? 1u : 0u);
    RenderOptions one, many;
    one.threads = 1;
    many.threads = 2;
    many.tileSize = 7;
    EXPECT_TRUE(sameFilm(renderScene(s, *scene, one).film, renderScene(s, *scene, many).film)) << shared;
  }
}

}  // namespace
}  // namespace ct
