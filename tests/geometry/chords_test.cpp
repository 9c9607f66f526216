// Round cubic curves traced as round linear chords (geometry/chords.h,
// geometry.chord_tolerance): the chord count keeps the chord tube within the
// tolerance, hits are projected back onto the exact curve, the chains are closed at
// the ends and at kinks, and rays leave chord hits without meeting the tube again.

#include "geometry/chords.h"

#include "curves/piecewise_bezier_curve.h"
#include "geometry_test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ct {
namespace {

using test::curveDesc;
using test::ray;

constexpr double kTolerance = 0.05;

glm::dvec4 bernstein3(const std::array<glm::dvec4, 4>& b, double u) {
  const double v = 1.0 - u;
  return v * v * v * b[0] + 3.0 * u * v * v * b[1] + 3.0 * u * u * v * b[2] + u * u * u * b[3];
}

TEST(Chords, TheChordTubeStaysWithinTheToleranceOfTheRadius) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int tested = 0;
  for (int k = 0; k < 200; ++k) {
    std::array<glm::dvec4, 4> bz;
    for (auto& p : bz) p = glm::dvec4(u(rng), u(rng), u(rng), 0.05 + 0.02 * u(rng));
    const double rmax = std::max(std::max(bz[0].w, bz[1].w), std::max(bz[2].w, bz[3].w));
    ChordRule rule;
    rule.tolerance = kTolerance;
    ASSERT_DOUBLE_EQ(allowedChordDeviation(bz, rule), kTolerance * rmax);
    const int n = chordCount(bz, kTolerance * rmax);
    if (n == 0) continue;  // too bent for kMaxChordsPerPiece chords at this radius
    ++tested;
    double worst = 0.0;
    for (int j = 0; j < n; ++j) {
      const glm::dvec4 a = bernstein3(bz, static_cast<double>(j) / n), b = bernstein3(bz, static_cast<double>(j + 1) / n);
      for (int s = 0; s <= 50; ++s) {
        const double f = s / 50.0;
        const glm::dvec4 exact = bernstein3(bz, (j + f) / n), chord = a + f * (b - a);
        worst = std::max(worst, glm::length(glm::dvec3(exact - chord)) + std::abs(exact.w - chord.w));
      }
    }
    EXPECT_LE(worst, kTolerance * rmax) << "piece " << k << ", " << n << " chords";
    EXPECT_LE(worst, chordDeviationBound(bz, n));
  }
  EXPECT_GT(tested, 20);
}

TEST(Chords, StraightPiecesNeedOneChordAndUntraceableOnesNone) {
  const std::array<glm::dvec4, 4> straight{glm::dvec4(0, 0, 0, 0.1), glm::dvec4(1, 0, 0, 0.1), glm::dvec4(2, 0, 0, 0.1),
                                           glm::dvec4(3, 0, 0, 0.1)};
  EXPECT_EQ(chordCount(straight, kTolerance * 0.1), 1);
  // A quarter-circle-like bend of radius 1 at tube radius 0.002: both second differences
  // have length 0.461, so the bound 6 * 0.461 / (8 n^2) <= 0.05 * 0.002 needs n >= 59 > 32.
  const std::array<glm::dvec4, 4> bent{glm::dvec4(0, 0, 0, 0.002), glm::dvec4(0.55, 0, 0, 0.002),
                                       glm::dvec4(1, 0.45, 0, 0.002), glm::dvec4(1, 1, 0, 0.002)};
  EXPECT_EQ(chordCount(bent, kTolerance * 0.002), 0);
  EXPECT_EQ(chordCount(bent, 20.0 * 0.002), 3);  // sqrt(2.77 / (8 * 20 * 0.002)) = 2.9
  ChordRule rule;
  rule.tolerance = kTolerance;
  std::array<glm::dvec4, 4> thin = straight;
  for (auto& p : thin) p.w = 0.0;
  EXPECT_EQ(allowedChordDeviation(thin, rule), 0.0);
  EXPECT_EQ(chordCount(straight, 0.0), 0);
  rule.tolerance = 0.0;
  EXPECT_EQ(allowedChordDeviation(straight, rule), 0.0);
}

TEST(Chords, CloseToTheCameraThePixelBoundTakesOver) {
  // A piece of radius 0.1 at x in [0, 3]; an orthographic view 2 units high on 200 pixels:
  // a pixel is 0.01, so 0.1 pixel (0.001) is below 5 % of the radius (0.005).
  const std::array<glm::dvec4, 4> bz{glm::dvec4(0, 0, 0, 0.1), glm::dvec4(1, 0.5, 0, 0.1), glm::dvec4(2, 0.5, 0, 0.1),
                                     glm::dvec4(3, 0, 0, 0.1)};
  ChordRule rule;
  rule.tolerance = kTolerance;
  rule.pixelTolerance = 0.1;
  rule.camera = test::orthoCamera(2.0);
  rule.imageHeight = 200;
  EXPECT_NEAR(allowedChordDeviation(bz, rule), 0.001, 1e-12);
  rule.imageHeight = 20;  // a pixel of 0.1: the radius bound is the smaller
  EXPECT_NEAR(allowedChordDeviation(bz, rule), 0.005, 1e-12);
  // Perspective from inside the piece's box: no chord is close enough.
  rule.camera.type = CameraDesc::Type::Perspective;
  rule.camera.eye = Vec3(1.5, 0.2, 0.0);
  EXPECT_EQ(allowedChordDeviation(bz, rule), 0.0);
}

/// Bent tubes with a kink (as in spawn_ray_test), radius r.
SceneDesc bentTubes(double r, bool endCaps = true) {
  std::vector<CurveDesc> curves;
  curves.push_back(curveDesc(makeBezier({{-1, 0, 0}, {-0.5, 1, 0}, {0.5, 1, 0.5}, {1, 0, 0}, {1.5, -1, 0},
                                         {2, 0, 1}, {2.5, 0.5, 0.5}},
                                        3),
                             r, CurveDesc::Shape::Round, "kinked"));
  curves.push_back(curveDesc(makeBezier({{0, 2, 0}, {0.6, 2.4, 0.3}, {1.4, 2.0, -0.2}, {2, 2.6, 0}}), 0.7 * r,
                             CurveDesc::Shape::Round, "arc"));
  for (CurveDesc& c : curves) c.endCaps = endCaps;
  return test::sceneWith(std::move(curves));
}

GeometryOptions chordOptions(int threads = 0) {
  GeometryOptions o;
  o.chordTolerance = kTolerance;
  o.threads = threads;
  return o;
}

/// Rays from random directions at random points of each curve.
std::vector<Ray> raysAtCurves(const SceneDesc& desc, unsigned seed, int perCurve) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  auto unit = [&] {
    const float z = 2.0f * u(rng) - 1.0f, phi = 6.2831853f * u(rng);
    const float s = std::sqrt(std::max(0.0f, 1.0f - z * z));
    return Vec3f(s * std::cos(phi), s * std::sin(phi), z);
  };
  std::vector<Ray> rays;
  for (const CurveDesc& c : desc.curves) {
    for (int k = 0; k < perCurve; ++k) {
      const Vec3f target(glm::vec3(c.curve->position(0.02 + 0.96 * u(rng))));
      const Vec3f from = target + 3.0f * unit() + 0.05f * unit();
      rays.push_back(ray(from, target - from));
    }
  }
  return rays;
}

TEST(Chords, HitsLieWithinTheToleranceOfTheExactTubeAndAreShadedByIt) {
  const double r = 0.06;
  const SceneDesc desc = bentTubes(r);
  auto exact = test::build(desc);
  auto chords = test::build(desc, chordOptions());
  ASSERT_TRUE(chords.warnings.empty()) << chords.warnings.front();
  const BuildStats& st = chords.scene->stats();
  EXPECT_EQ(exact.scene->stats().chords, 0u);
  EXPECT_GT(st.chords, st.chordPieces);
  EXPECT_EQ(st.chordPieces, st.tracedSegments);
  int hits = 0, bothHit = 0, agree = 0;
  for (const Ray& q : raysAtCurves(desc, 3, 1500)) {
    SurfaceHit h, e;
    if (!chords.scene->intersect(q, h)) continue;
    ++hits;
    ASSERT_EQ(h.kind, SurfaceHit::Kind::Curve);
    const CurveDesc& c = desc.curves[h.curveIndex];
    const double rc = c.radius.values[0];
    // Independent of the geometry code: the curve's own position at the reported t.
    const Vec3 axis = c.curve->position(h.curveParam);
    const Vec3 off = Vec3(h.position) - axis;
    const double dist = glm::length(off);
    // The reported t is the foot of the perpendicular (up to float rounding of the hit
    // point), except on the spheres that close the ends and fill the kink.
    const Vec3 tangent = glm::normalize(c.curve->evaluate(h.curveParam).d1);
    bool onSphere = h.curveParam == c.curve->domain().lo || h.curveParam == c.curve->domain().hi;
    for (double j : c.curve->joints()) onSphere = onSphere || std::abs(h.curveParam - j) < 1e-9;
    if (!onSphere) {
      EXPECT_LE(std::abs(glm::dot(off, tangent)), 1e-4) << "t " << h.curveParam;
    }
    EXPECT_NEAR(dist, rc, kTolerance * rc * 1.01 + 1e-5) << "t " << h.curveParam;
    // Shading: the exact tube's normal there; the chord tube's normal is close to it.
    EXPECT_GT(glm::dot(Vec3(h.shadingNormal), off / dist), 0.99999);
    EXPECT_GT(glm::dot(h.shadingNormal, h.geometricNormal), 0.99f);
    EXPECT_GT(h.surfaceSlack, 0.0f);
    if (exact.scene->intersect(q, e)) {
      ++bothHit;
      if (e.curveIndex == h.curveIndex && std::abs(e.curveParam - h.curveParam) < 0.02) ++agree;
    }
  }
  EXPECT_GT(hits, 2000);
  // Rays aimed at the curves hit both surfaces, at the same place, but for grazing ones.
  EXPECT_GT(bothHit, hits * 97 / 100);
  EXPECT_GT(agree, bothHit * 99 / 100);
}

TEST(Chords, ChainsAreClosedAtTheEndsAndTheBuildDoesNotDependOnThreads) {
  const double r = 0.06;
  const SceneDesc desc = bentTubes(r);
  auto one = test::build(desc, chordOptions(1));
  auto two = test::build(desc, chordOptions(2));
  EXPECT_EQ(one.scene->stats().chords, two.scene->stats().chords);
  for (const Ray& q : raysAtCurves(desc, 4, 300)) {
    SurfaceHit a, b;
    const bool ha = one.scene->intersect(q, a), hb = two.scene->intersect(q, b);
    ASSERT_EQ(ha, hb);
    if (!ha) continue;
    EXPECT_EQ(a.distance, b.distance);
    EXPECT_EQ(a.curveParam, b.curveParam);
  }
  // Straight at the start of the kinked curve, along its tangent: the chain's end sphere
  // is hit r before the end point, as the exact tube's cap is. The "arc" curve ends the same.
  for (std::size_t i = 0; i < desc.curves.size(); ++i) {
    const Curve& c = *desc.curves[i].curve;
    const double rc = desc.curves[i].radius.values[0];
    const Vec3 p0 = c.position(0.0), t0 = glm::normalize(c.evaluate(0.0).d1);
    const Vec3 from = p0 - 2.0 * t0;
    SurfaceHit cap;
    ASSERT_TRUE(one.scene->intersect(ray(Vec3f(from), Vec3f(t0)), cap)) << desc.curves[i].name;
    EXPECT_EQ(cap.curveIndex, i);
    EXPECT_NEAR(cap.distance, 2.0 - rc, 1e-4);
    EXPECT_NEAR(cap.curveParam, 0.0, 1e-6);
  }
  // Curves drawn open (no end caps) stay exact: a chain cannot be open.
  auto open = test::build(bentTubes(r, false), chordOptions());
  EXPECT_EQ(open.scene->stats().chords, 0u);
}

TEST(Chords, TheRendersRaysMustPayForTheExtraChords) {
  const SceneDesc desc = bentTubes(0.06);
  auto all = test::build(desc, chordOptions());
  const BuildStats& st = all.scene->stats();
  const double extra = static_cast<double>(st.chords - st.chordPieces);
  ASSERT_GT(extra, 10.0);
  GeometryOptions o = chordOptions();
  o.chordsPerRay = 0.5;
  o.split.piecesPerRay = o.split.refinePiecesPerRay = 0.0;  // pieces as without rays
  // Just enough rays: every chord; one chord short: none, and the build says how many it wanted.
  o.split.expectedRays = extra / 0.5;
  auto paid = test::build(desc, o);
  EXPECT_EQ(paid.scene->stats().chords, st.chords);
  EXPECT_EQ(paid.scene->stats().wantedChords, 0u);
  o.split.expectedRays = (extra - 1.0) / 0.5;
  auto refused = test::build(desc, o);
  EXPECT_EQ(refused.scene->stats().chords, 0u);
  EXPECT_EQ(refused.scene->stats().wantedChords, st.chords);
  // Exact again, with its end caps: the ray along the start tangent meets the cap.
  const Curve& c = *desc.curves[0].curve;
  const Vec3 p0 = c.position(0.0), t0 = glm::normalize(c.evaluate(0.0).d1);
  SurfaceHit cap;
  ASSERT_TRUE(refused.scene->intersect(ray(Vec3f(p0 - 2.0 * t0), Vec3f(t0)), cap));
  EXPECT_NEAR(cap.distance, 2.0 - 0.06, 1e-4);
}

TEST(Chords, RaysLeaveChordHitsWithoutMeetingTheTubeAgain) {
  const double r = 0.06;
  const SceneDesc desc = bentTubes(r);
  auto built = test::build(desc, chordOptions());
  const TraceableScene& scene = *built.scene;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  auto hemisphere = [&](const Vec3f& n) {
    Vec3f v;
    do v = Vec3f(u(rng), u(rng), u(rng));
    while (glm::length(v) > 1.0f || glm::length(v) < 1e-3f);
    v = glm::normalize(v);
    return glm::dot(v, n) >= 0.0f ? v : -v;
  };
  // A re-hit nearer than a tenth of the radius is acne (bends bring the tube back
  // only further away).
  const float nearby = static_cast<float>(0.1 * r);
  int surfaceAcne = 0, exitAcne = 0, exitAcneWithoutSlack = 0, tested = 0;
  for (const Ray& q : raysAtCurves(desc, 5, 1000)) {
    SurfaceHit h;
    if (!scene.intersect(q, h)) continue;
    ++tested;
    auto again = [&](const SurfaceHit& from, const Vec3f& dir) {
      SurfaceHit a;
      const Ray s = scene.spawnRay(from, dir);
      return scene.intersect(s, a) && a.curveIndex == from.curveIndex && a.distance * glm::length(s.direction) < nearby;
    };
    for (int k = 0; k < 4; ++k) surfaceAcne += again(h, hemisphere(h.geometricNormal));
    // Where a hair fibre's ray leaves (render/hair_vertex.cpp): on the exact tube around
    // the axis the shading normal points from, in the direction of the new ray.
    const Vec3f axis = h.position - h.radius * h.shadingNormal;
    for (int k = 0; k < 4; ++k) {
      const Vec3f dir = hemisphere(h.shadingNormal);
      const Vec3f perp = dir - glm::dot(dir, h.tangent) * h.tangent;
      if (glm::length(perp) < 0.3f) continue;  // along the fibre: leaves through the tube's wall far away
      SurfaceHit exitHit = h;
      exitHit.geometricNormal = exitHit.shadingNormal = glm::normalize(perp);
      exitHit.position = axis + h.radius * exitHit.geometricNormal;
      exitAcne += again(exitHit, dir);
      exitHit.surfaceSlack = 0.0f;  // the control: started on the exact tube alone
      exitAcneWithoutSlack += again(exitHit, dir);
    }
  }
  EXPECT_GT(tested, 1500);
  EXPECT_EQ(surfaceAcne, 0);
  EXPECT_EQ(exitAcne, 0);
  EXPECT_GT(exitAcneWithoutSlack, 0);
}

}  // namespace
}  // namespace ct
