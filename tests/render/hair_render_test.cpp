// The hair BSDF inside the renderer: the offset h taken from SurfaceHit::across,
// rays leaving the fibre from its exit point, an in-scene white furnace, and
// tiny renders of strands (finite, lit, identical for any thread count).
#include "render_test_util.h"

#include "curves/piecewise_bezier_curve.h"
#include "render/hair_vertex.h"
#include "render/integrator.h"
#include "render/sampling.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ct {
namespace {

using test::addCurve;
using test::buildAndRender;
using test::orthoScene;
using test::straightLineX;

MaterialDesc hairMaterial(HairDesc::Absorption mode, Vec3 sigmaA = Vec3(0.0)) {
  MaterialDesc m;
  m.name = "hair";
  m.type = MaterialDesc::Type::Hair;
  m.hair.absorption = mode;
  m.hair.sigmaA = sigmaA;
  m.hair.betaM = 0.3;
  m.hair.betaN = 0.3;
  m.hair.alpha = 2.0;
  return m;
}

LightDesc constantSky(double radiance) {
  LightDesc l;
  l.type = LightDesc::Type::Sky;
  l.horizonColor = l.zenithColor = Vec3(1.0);
  l.intensity = radiance;
  return l;
}

/// The model's offset of a round-tube hit from geometry alone: (n x wo_perp) . T / |wo_perp|.
float geometricOffset(const SurfaceHit& hit, const glm::vec3& wo) {
  const glm::vec3 t = glm::normalize(hit.tangent);
  const glm::vec3 axisPoint(hit.position.x, 0.0f, 0.0f);  // the tube lies on the x axis
  const glm::vec3 n = glm::normalize(hit.position - axisPoint);
  const glm::vec3 perp = glm::normalize(wo - glm::dot(wo, t) * t);
  return glm::dot(glm::cross(n, perp), t);
}

TEST(HairRender, AcrossIsTheModelOffset) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (auto shape : {CurveDesc::Shape::Round, CurveDesc::Shape::Flat}) {
    SceneDesc s = orthoScene(8, 8, 2.0, 1);
    const double r = 0.3;
    addCurve(s, straightLineX(3.0), r, shape);
    const auto scene = test::build(s);
    for (int k = 0; k < 200; ++k) {
      // Rays from random directions aimed at random offsets from the axis.
      const glm::vec3 d = glm::normalize(glm::vec3(0.6f * u(rng), 0.8f * u(rng), -1.0f));
      const glm::vec3 side = glm::normalize(glm::cross(glm::vec3(1, 0, 0), d));
      const float offset = 0.95f * u(rng);
      Ray ray;
      ray.origin = glm::vec3(0.5f * u(rng), 0.0f, 0.0f) + static_cast<float>(r) * offset * side - 5.0f * d;
      ray.direction = d;
      SurfaceHit hit;
      ASSERT_TRUE(scene->intersect(ray, hit));
      // across = R . normalize(T x d): the offset along T x d in radii.
      EXPECT_NEAR(hit.across, offset, 2e-3f);
      if (shape == CurveDesc::Shape::Round) {
        EXPECT_NEAR(hit.across, geometricOffset(hit, -d), 2e-3f);
      }
    }
  }
}

TEST(HairRender, ScatteredRaysLeaveTheFibre) {
  // One straight tube: a ray leaving it may never meet it again. Starting at the
  // hit point instead, a transmitted (inward) direction re-hits the same tube.
  const HairBsdf bsdf(glm::vec3(0.2f), 0.3, 0.3, 2.0, 1.55);
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (auto shape : {CurveDesc::Shape::Round, CurveDesc::Shape::Flat, CurveDesc::Shape::Ribbon}) {
    SceneDesc s = orthoScene(8, 8, 2.0, 1);
    addCurve(s, straightLineX(3.0), 0.2, shape);
    if (shape == CurveDesc::Shape::Ribbon) s.curves.back().ribbonUp = Vec3(0.0, 0.3, 1.0);
    const auto scene = test::build(s);
    int naiveRehits = 0, rehits = 0, shadowRehits = 0, trials = 0;
    for (int k = 0; k < 100; ++k) {
      const glm::vec3 d = glm::normalize(glm::vec3(u(rng) - 0.5f, 0.5f * (u(rng) - 0.5f), -1.0f));
      Ray ray;
      ray.origin = glm::vec3(2.0f * u(rng) - 1.0f, 0.36f * (u(rng) - 0.5f), 5.0f);
      ray.direction = d;
      SurfaceHit hit;
      if (!scene->intersect(ray, hit)) continue;
      const HairVertex vertex(bsdf, hit, -d, s);
      for (int j = 0; j < 40; ++j) {
        glm::vec3 wi, weight;
        float pdf = 0.0f;
        if (j % 2 == 0) {
          if (!vertex.sample(u(rng), {u(rng), u(rng)}, wi, weight, pdf)) continue;
        } else {
          wi = sampleUniformSphere({u(rng), u(rng)});
        }
        ++trials;
        SurfaceHit again;
        rehits += scene->intersect(scene->spawnRay(vertex.exitPoint(wi), wi), again);
        // A shadow ray to a point off the (extended) tube; a point inside the extended
        // cylinder, beyond the tube's end, is reached only through the tube.
        const glm::vec3 target = hit.position + 10.0f * wi;
        if (glm::length(glm::vec2(target.y, target.z)) > 0.4f)
          shadowRehits += scene->occluded(scene->spawnRayTo(vertex.exitPointTowards(target), target));
        naiveRehits += scene->intersect(scene->spawnRay(hit, wi), again);
      }
    }
    EXPECT_GT(trials, 400);
    EXPECT_EQ(rehits, 0) << "shape " << static_cast<int>(shape);
    EXPECT_EQ(shadowRehits, 0) << "shape " << static_cast<int>(shape);
    if (shape == CurveDesc::Shape::Round) {
      EXPECT_GT(naiveRehits, trials / 10);
    }
  }
}

SceneDesc strandScene(int width, int height, int spp) {
  SceneDesc s = orthoScene(width, height, 2.0, spp);
  s.materials.push_back(hairMaterial(HairDesc::Absorption::Melanin));
  s.materials.back().hair.eumelanin = 0.8;
  s.materials.back().hair.pheomelanin = 0.3;
  for (int i = 0; i < 5; ++i) {
    const double y = -0.6 + 0.3 * i;
    addCurve(s,
             makeBezier({{-1.2, y, 0.0}, {-0.4, y + 0.25, 0.3}, {0.4, y - 0.25, -0.3}, {1.2, y + 0.1, 0.0}}),
             0.04 + 0.01 * i, i % 2 ? CurveDesc::Shape::Flat : CurveDesc::Shape::Round);
    s.curves.back().material = 1;
  }
  LightDesc key;
  key.type = LightDesc::Type::Distant;
  key.direction = Vec3(0.4, 0.7, 0.6);
  key.intensity = 3.0;
  s.lights.push_back(key);
  s.lights.push_back(constantSky(0.3));
  return s;
}

TEST(HairRender, StrandsRenderFiniteLitAndDeterministic) {
  SceneDesc s = strandScene(32, 24, 4);
  s.film.transparent = true;  // alpha tells the strands from the sky
  const RenderResult a = buildAndRender(s, 1);
  const RenderResult b = buildAndRender(s, 3);
  double hairSum = 0.0;
  int hairPixels = 0;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x) {
      const PixelValue& p = a.film.at(x, y);
      const PixelValue& q = b.film.at(x, y);
      for (int k = 0; k < 3; ++k) {
        ASSERT_TRUE(std::isfinite(p.color[k]));
        EXPECT_EQ(p.color[k], q.color[k]) << x << "," << y;  // bit-identical across thread counts
      }
      if (p.alpha > 0.5f) {
        hairSum += (p.color.x + p.color.y + p.color.z) / 3.0;
        ++hairPixels;
      }
    }
  ASSERT_GT(hairPixels, 40);
  EXPECT_GT(hairSum / hairPixels, 0.02);  // lit, not black
}

TEST(HairRender, WhiteFurnaceInTheRenderer) {
  // sigma_a = 0 fibres under a constant sky of radiance 1: every path ends in the
  // sky with throughput 1, so every pixel is 1 (NEE + BSDF sampling with MIS, exit
  // points, full-sphere light sampling). Rays trapped in a tube would darken it.
  SceneDesc s = orthoScene(24, 16, 1.2, 64);
  s.film.transparent = true;  // alpha tells the strands from the sky
  s.integrator.maxDepth = 100;
  s.materials.push_back(hairMaterial(HairDesc::Absorption::Coefficient));
  for (int i = 0; i < 3; ++i) {
    addCurve(s, makeBezier({{-1.0, -0.3 + 0.25 * i, 0.1 * i}, {-0.3, 0.1 + 0.2 * i, 0.2}, {0.3, -0.2, -0.1}, {1.0, 0.2, 0.0}}),
             0.12, i == 1 ? CurveDesc::Shape::Flat : CurveDesc::Shape::Round);
    s.curves.back().material = 1;
  }
  s.lights.push_back(constantSky(1.0));
  const RenderResult r = buildAndRender(s, 2);
  double sum = 0.0;
  int n = 0;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 24; ++x) {
      const PixelValue& p = r.film.at(x, y);
      if (p.alpha < 0.999f) continue;  // fully covered pixels only
      sum += (p.color.x + p.color.y + p.color.z) / 3.0;
      ++n;
      EXPECT_NEAR(p.color.y, 1.0f, 0.15f) << x << "," << y;
    }
  ASSERT_GT(n, 20);
  EXPECT_NEAR(sum / n, 1.0, 0.02);
}

}  // namespace
}  // namespace ct
