// Secondary rays started with spawnRay / spawnRayTo: no acne (re-hitting the
// surface they leave) and no leaks (escaping through the surface they enter).
// Each check has a naive control (origin = hit point, tnear = 0) showing that
// the measurement does detect acne.

#include "curves/piecewise_bezier_curve.h"
#include "geometry/ray_offset.h"
#include "geometry_test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace ct {
namespace {

using test::curveDesc;
using test::ray;
using Shape = CurveDesc::Shape;

class Sampler {
 public:
  explicit Sampler(unsigned seed) : m_rng(seed) {}
  float uniform() { return m_u(m_rng); }
  Vec3f unitVector() {
    const float z = 2.0f * uniform() - 1.0f, phi = 6.2831853f * uniform();
    const float s = std::sqrt(std::max(0.0f, 1.0f - z * z));
    return {s * std::cos(phi), s * std::sin(phi), z};
  }
  /// Cosine-weighted direction around unit n (what a diffuse bounce draws).
  Vec3f cosineAround(const Vec3f& n) {
    Vec3f v = n + unitVector();
    return glm::length(v) > 1e-6f ? glm::normalize(v) : n;
  }
  /// Uniform direction in the hemisphere of n (grazing directions included).
  Vec3f hemisphere(const Vec3f& n) {
    const Vec3f v = unitVector();
    return glm::dot(v, n) >= 0.0f ? v : -v;
  }

 private:
  std::mt19937 m_rng;
  std::uniform_real_distribution<float> m_u{0.0f, 1.0f};
};

/// Random straight tubes: convex, so any re-hit of the tube a ray leaves is acne.
SceneDesc straightTubes(Shape shape, unsigned seed) {
  Sampler s(seed);
  std::vector<CurveDesc> curves;
  for (int i = 0; i < 12; ++i) {
    const Vec3 c = Vec3(glm::vec3(8.0f * s.uniform() - 4.0f, 8.0f * s.uniform() - 4.0f, 8.0f * s.uniform() - 4.0f));
    const Vec3 a = Vec3(s.unitVector()) * (0.5 + s.uniform());
    const double r = 0.01 + 0.2 * s.uniform();
    std::string name = "tube";
    name += std::to_string(i);  // (not "tube" + ...: GCC 12 warns falsely on it, -Wrestrict)
    curves.push_back(curveDesc(makeBezier({c - a, c - a / 3.0, c + a / 3.0, c + a}), r, shape, name));
  }
  return test::sceneWith(std::move(curves));
}

/// Hits found by shooting at each curve's middle from random directions.
std::vector<SurfaceHit> hitsOnCurves(const TraceableScene& scene, const SceneDesc& desc, Sampler& s, int perCurve) {
  std::vector<SurfaceHit> out;
  for (const CurveDesc& c : desc.curves) {
    for (int k = 0; k < perCurve; ++k) {
      const Vec3f target(glm::vec3(c.curve->position(0.15 + 0.7 * s.uniform())));
      const Vec3f from = target + 3.0f * s.unitVector() + 0.1f * s.unitVector();
      SurfaceHit hit;
      if (scene.intersect(ray(from, target - from), hit)) out.push_back(hit);
    }
  }
  return out;
}

/// Whether two hits lie on the same tube or ribbon of the same curve (static curves of
/// one type share an Embree geometry; end caps and joints are a geometry of their own).
bool sameSurface(const SurfaceHit& a, const SurfaceHit& b) { return a.geomID == b.geomID && a.curveIndex == b.curveIndex; }

/// Ray a naive renderer would start: at the hit point with tnear = 0.
Ray naive(const SurfaceHit& h, const Vec3f& dir) { return ray(h.position, dir); }

/// How many spawned rays come back to the curve they left within maxDistance.
template <class MakeRay>
int selfHits(const TraceableScene& scene, const std::vector<SurfaceHit>& hits, Sampler& s, bool cosine,
             float maxDistance, MakeRay make) {
  int count = 0;
  for (const SurfaceHit& h : hits) {
    for (int k = 0; k < 8; ++k) {
      const Vec3f dir = cosine ? s.cosineAround(h.geometricNormal) : s.hemisphere(h.geometricNormal);
      SurfaceHit again;
      const Ray r = make(h, dir);
      if (scene.intersect(r, again) && sameSurface(again, h) &&
          again.distance * glm::length(r.direction) < maxDistance) {
        ++count;
      }
    }
  }
  return count;
}

TEST(SpawnRay, NoAcneOnRoundTubes) {
  const SceneDesc desc = straightTubes(Shape::Round, 1);
  auto built = test::build(desc);
  Sampler s(2);
  const std::vector<SurfaceHit> hits = hitsOnCurves(*built.scene, desc, s, 300);
  ASSERT_GT(hits.size(), 3000u);
  const float inf = std::numeric_limits<float>::infinity();
  auto spawn = [&](const SurfaceHit& h, const Vec3f& d) { return built.scene->spawnRay(h, d); };
  EXPECT_EQ(selfHits(*built.scene, hits, s, false, inf, spawn), 0);
  EXPECT_EQ(selfHits(*built.scene, hits, s, true, inf, spawn), 0);
  // The control: starting at the hit point, a large share of rays re-hit the tube.
  EXPECT_GT(selfHits(*built.scene, hits, s, false, inf, naive), static_cast<int>(hits.size()));
}

TEST(SpawnRay, NoLeakThroughRoundTubes) {
  const SceneDesc desc = straightTubes(Shape::Round, 3);
  auto built = test::build(desc);
  Sampler s(4);
  const std::vector<SurfaceHit> hits = hitsOnCurves(*built.scene, desc, s, 300);
  ASSERT_GT(hits.size(), 3000u);
  const float scale = static_cast<float>(std::max(glm::length(built.scene->bounds().lo), glm::length(built.scene->bounds().hi)));
  int escaped = 0, wrongDistance = 0, coneEscaped = 0;
  for (const SurfaceHit& h : hits) {
    // Towards the axis: the far wall, 2 r away (a chord through the axis) less the
    // inward offset of the origin.
    const Vec3f in = -h.geometricNormal;
    SurfaceHit far;
    const float eps = surfaceOffset(h.position, h.radius, scale);
    if (!built.scene->intersect(built.scene->spawnRay(h, in), far) || far.curveIndex != h.curveIndex) {
      ++escaped;
    } else if (sameSurface(far, h) && std::abs(far.distance - 2.0f * h.radius) > 2.0f * eps + 1e-4f * h.radius) {
      ++wrongDistance;  // (from an end cap the ray goes on into the tube: no fixed distance)
    }
    // Into the tube at up to 60 degrees from the inward normal.
    Vec3f d = s.cosineAround(in);
    if (glm::dot(d, in) < 0.5f) d = glm::normalize(d + in);
    if (!built.scene->intersect(built.scene->spawnRay(h, d), far) || far.curveIndex != h.curveIndex) ++coneEscaped;
  }
  EXPECT_EQ(escaped, 0);
  EXPECT_EQ(wrongDistance, 0);
  EXPECT_EQ(coneEscaped, 0);
}

TEST(SpawnRay, NoAcneOnCurvedTubesAndKinks) {
  // Bent tubes (radius a fifth of the curvature radius) with a kink: rays leaving
  // the inside of a bend may legitimately meet the tube again, but never within a
  // tenth of the radius when they leave in cosine-distributed directions.
  std::vector<CurveDesc> curves;
  curves.push_back(curveDesc(makeBezier({{-1, 0, 0}, {-0.5, 1, 0}, {0.5, 1, 0.5}, {1, 0, 0}, {1.5, -1, 0},
                                         {2, 0, 1}, {2.5, 0.5, 0.5}},
                                        3),
                             0.06));
  curves.push_back(curveDesc(makeBezier({{0, 2, 0}, {0.6, 2.4, 0.3}, {1.4, 2.0, -0.2}, {2, 2.6, 0}}), 0.04));
  const SceneDesc desc = test::sceneWith(std::move(curves));
  auto built = test::build(desc);
  ASSERT_TRUE(built.warnings.empty()) << built.warnings.front();
  Sampler s(5);
  std::vector<SurfaceHit> hits = hitsOnCurves(*built.scene, desc, s, 1500);
  ASSERT_GT(hits.size(), 2000u);
  auto spawn = [&](const SurfaceHit& h, const Vec3f& d) { return built.scene->spawnRay(h, d); };
  EXPECT_EQ(selfHits(*built.scene, hits, s, true, 0.006f, spawn), 0);
  EXPECT_GT(selfHits(*built.scene, hits, s, true, 0.006f, naive), static_cast<int>(hits.size()));
}

TEST(SpawnRay, FlatRibbonsDoNotMeetThemselvesNearby) {
  // A ray-facing ribbon turns towards every ray, so a new ray sees it turned towards
  // itself through the axis; Embree's ribbon test does not report it next to the
  // origin (ray_offset.h). Straight ribbons: any re-hit would be an artefact.
  const SceneDesc desc = straightTubes(Shape::Flat, 6);
  auto built = test::build(desc);
  Sampler s(7);
  const std::vector<SurfaceHit> hits = hitsOnCurves(*built.scene, desc, s, 200);
  ASSERT_GT(hits.size(), 2000u);
  int near = 0, anywhere = 0, rays = 0;
  for (const SurfaceHit& h : hits) {
    for (int k = 0; k < 8; ++k) {
      const Vec3f dir = s.unitVector();  // any direction: a ribbon has no inside
      SurfaceHit x;
      ++rays;
      if (built.scene->intersect(built.scene->spawnRay(h, dir), x) && sameSurface(x, h)) {
        ++anywhere;
        if (x.distance < 2.0f * h.radius) ++near;
      }
    }
  }
  EXPECT_EQ(near, 0);
  EXPECT_LE(anywhere, rays / 1000);
}

TEST(SpawnRay, NormalOrientedRibbonsBothSides) {
  const SceneDesc desc = straightTubes(Shape::Ribbon, 8);
  auto built = test::build(desc);
  Sampler s(9);
  const std::vector<SurfaceHit> hits = hitsOnCurves(*built.scene, desc, s, 200);
  ASSERT_GT(hits.size(), 800u);
  int again = 0;
  for (const SurfaceHit& h : hits) {
    for (int k = 0; k < 8; ++k) {
      const Vec3f dir = s.unitVector();  // either side of the ribbon
      SurfaceHit x;
      if (built.scene->intersect(built.scene->spawnRay(h, dir), x) && sameSurface(x, h)) ++again;
    }
  }
  EXPECT_EQ(again, 0);
}

TEST(SpawnRay, SpheresAndTrianglesNeitherAcneNorLeak) {
  SceneDesc desc = test::sceneWith({});
  Sampler s(10);
  for (int i = 0; i < 6; ++i) {
    ObjectDesc o;
    o.type = ObjectDesc::Type::Sphere;
    o.center = Vec3(glm::vec3(20.0f * s.uniform() - 10.0f, 20.0f * s.uniform() - 10.0f, 20.0f * s.uniform() - 10.0f));
    o.radius = 0.05 + 2.0 * s.uniform();
    desc.objects.push_back(o);
  }
  ObjectDesc mesh;
  mesh.type = ObjectDesc::Type::Mesh;
  for (int i = 0; i < 8; ++i) {
    const Vec3 c = Vec3(glm::vec3(30.0f * s.uniform() - 15.0f, 30.0f * s.uniform() - 15.0f, 30.0f * s.uniform() - 15.0f));
    const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
    for (int k = 0; k < 3; ++k) mesh.vertices.push_back(c + 3.0 * Vec3(s.unitVector()));
    mesh.triangles.push_back({base, base + 1, base + 2});
  }
  desc.objects.push_back(mesh);
  auto built = test::build(desc);
  const float scale = static_cast<float>(std::max(glm::length(built.scene->bounds().lo), glm::length(built.scene->bounds().hi)));
  int spheresHit = 0, trianglesHit = 0, acne = 0, naiveAcne = 0, leak = 0;
  for (int i = 0; i < 40000; ++i) {
    const Vec3f o = 40.0f * s.unitVector();
    const Vec3f target = 12.0f * s.unitVector() * s.uniform();
    SurfaceHit h;
    if (!built.scene->intersect(ray(o, target - o), h)) continue;
    const bool sphere = h.radius > 0.0f;
    (sphere ? spheresHit : trianglesHit)++;
    // Triangles are two-sided: leaving to either side must not come back.
    const Vec3f dir = sphere ? s.hemisphere(h.geometricNormal) : s.unitVector();
    SurfaceHit x;
    if (built.scene->intersect(built.scene->spawnRay(h, dir), x) && x.geomID == h.geomID && x.primID == h.primID) ++acne;
    if (built.scene->intersect(naive(h, dir), x) && x.geomID == h.geomID && x.primID == h.primID) ++naiveAcne;
    if (sphere) {
      // Through the centre: the far side at 2 R less the inward offset.
      const float eps = surfaceOffset(h.position, h.radius, scale);
      if (!built.scene->intersect(built.scene->spawnRay(h, -h.geometricNormal), x) || x.primID != h.primID ||
          std::abs(x.distance - 2.0f * h.radius) > 2.0f * eps + 1e-5f * h.radius) {
        ++leak;
      }
    }
  }
  ASSERT_GT(spheresHit, 1000);
  ASSERT_GT(trianglesHit, 1000);
  EXPECT_EQ(acne, 0);
  EXPECT_EQ(leak, 0);
  EXPECT_GT(naiveAcne, 100);
}

TEST(SpawnRay, ShadowRaysStopShortOfTheTarget) {
  SceneDesc desc = straightTubes(Shape::Round, 12);
  ObjectDesc light;
  light.type = ObjectDesc::Type::Sphere;
  light.center = Vec3(0, 12, 0);
  light.radius = 1.0;
  desc.objects.push_back(light);
  auto built = test::build(desc);
  Sampler s(13);
  const std::vector<SurfaceHit> hits = hitsOnCurves(*built.scene, desc, s, 100);
  int unoccluded = 0, reachedLight = 0;
  for (const SurfaceHit& h : hits) {
    // A point straight out from the tube: nothing in between on a convex tube
    // unless another tube is in the way (then the ray must report it).
    const Vec3f out = h.position + 0.5f * h.geometricNormal;
    const Ray r = built.scene->spawnRayTo(h, out);
    SurfaceHit x;
    const bool blocked = built.scene->intersect(r, x);
    EXPECT_FALSE(blocked && sameSurface(x, h)) << "shadow ray re-hit its tube";
    EXPECT_EQ(blocked, built.scene->occluded(r));
    if (!blocked) ++unoccluded;
    // Towards a point on the light sphere's surface: the light itself is not reported.
    const Vec3f onLight = Vec3f(0, 11, 0);
    const Ray l = built.scene->spawnRayTo(h, onLight);
    if (built.scene->intersect(l, x) && x.kind == SurfaceHit::Kind::Object) {
      ADD_FAILURE() << "shadow ray reached the light's surface";
    }
    if (!built.scene->occluded(l)) ++reachedLight;
  }
  EXPECT_GT(unoccluded, static_cast<int>(hits.size()) / 2);
  EXPECT_GT(reachedLight, 0);
}

}  // namespace
}  // namespace ct
