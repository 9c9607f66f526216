#include "render/environment_light.h"
#include "render/lights.h"
#include "render/sampling.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ct {
namespace {

/// Irradiance at p (normal n) by light sampling, with a fixed seed.
glm::dvec3 irradianceByLightSampling(const Light& light, const glm::vec3& p, const glm::vec3& n, int count) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  glm::dvec3 sum(0.0);
  for (int i = 0; i < count; ++i) {
    LightSample ls;
    if (!light.sample(p, n, {u(rng), u(rng)}, ls)) continue;
    const double c = std::max(0.0f, glm::dot(ls.wi, n));
    sum += glm::dvec3(ls.radiance) * c / static_cast<double>(ls.pdf);
  }
  return sum / static_cast<double>(count);
}

/// Irradiance at p by cosine-weighted hemisphere sampling and ray intersection with the light.
glm::dvec3 irradianceByHitting(const Light& light, const glm::vec3& p, const glm::vec3& n, int count) {
  std::mt19937 rng(10);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const Frame frame(n);
  glm::dvec3 sum(0.0);
  for (int i = 0; i < count; ++i) {
    const glm::vec3 wi = frame.toWorld(sampleCosineHemisphere({u(rng), u(rng)}));
    Ray r;
    r.origin = p;
    r.direction = wi;
    float t = 0.0f;
    glm::vec3 le(0.0f);
    if (light.intersect(r, 1e30f, t, le)) sum += glm::dvec3(le) * M_PI;  // cos / pdf = pi
  }
  return sum / static_cast<double>(count);
}

TEST(Lights, QuadIrradianceMatchesTheViewFactorFormula) {
  // A rectangle a x b at height h, parallel to the receiver, one corner straight above it:
  // E = L pi F with F = 1/(2 pi) [A/sqrt(1+A^2) atan(B/sqrt(1+A^2)) + B/sqrt(1+B^2) atan(A/sqrt(1+B^2))],
  // A = a/h, B = b/h (the standard differential-element-to-parallel-rectangle view factor).
  const double a = 2.0, b = 1.0, h = 1.5, L = 3.0;
  LightDesc d;
  d.type = LightDesc::Type::Quad;
  d.position = {0.0, h, 0.0};
  d.edge1 = {a, 0.0, 0.0};  // edge1 x edge2 = (0, -a b, 0): emits downwards
  d.edge2 = {0.0, 0.0, b};
  d.intensity = L;
  const auto light = makeLight(d);
  const double A = a / h, B = b / h;
  const double F = (A / std::sqrt(1 + A * A) * std::atan(B / std::sqrt(1 + A * A)) +
                    B / std::sqrt(1 + B * B) * std::atan(A / std::sqrt(1 + B * B))) /
                   (2.0 * M_PI);
  const double expected = L * M_PI * F;
  const glm::vec3 p(0.0f), n(0.0f, 1.0f, 0.0f);
  EXPECT_NEAR(irradianceByLightSampling(*light, p, n, 200000).x, expected, 0.01 * expected);
  EXPECT_NEAR(irradianceByHitting(*light, p, n, 400000).x, expected, 0.02 * expected);
  // One-sided: nothing above the quad receives light.
  LightSample ls;
  EXPECT_FALSE(light->sample({0.5f, 3.0f, 0.5f}, {0.0f, -1.0f, 0.0f}, {0.5f, 0.5f}, ls));
}

TEST(Lights, SphereIrradianceIsThatOfAPointSourceOfEqualPower) {
  // A uniformly emitting sphere of radiance L and radius R seen head-on from distance d:
  // E = L pi (R/d)^2 (sin^2 of the half-angle times pi), exactly.
  const double R = 0.5, dist = 3.0, L = 2.0;
  LightDesc d;
  d.type = LightDesc::Type::Sphere;
  d.position = {0.0, dist, 0.0};
  d.radius = R;
  d.intensity = L;
  const auto light = makeLight(d);
  const double expected = L * M_PI * (R / dist) * (R / dist);
  const glm::vec3 p(0.0f), n(0.0f, 1.0f, 0.0f);
  EXPECT_NEAR(irradianceByLightSampling(*light, p, n, 100000).x, expected, 0.005 * expected);
  EXPECT_NEAR(irradianceByHitting(*light, p, n, 800000).x, expected, 0.03 * expected);
}

TEST(Lights, PdfIntegratesToOneOverDirections) {
  LightDesc sphere;
  sphere.type = LightDesc::Type::Sphere;
  sphere.position = {1.0, 2.0, -1.0};
  sphere.radius = 0.8;
  LightDesc sun;
  sun.type = LightDesc::Type::Distant;
  sun.direction = {0.3, 1.0, 0.2};
  sun.angle = 20.0;
  LightDesc quad;
  quad.type = LightDesc::Type::Quad;
  quad.position = {-1.0, 2.0, -1.0};
  LightDesc sky;
  sky.type = LightDesc::Type::Sky;
  for (const LightDesc& d : {sphere, sun, quad, sky}) {
    const auto light = makeLight(d);
    const glm::vec3 p(0.1f, 0.0f, 0.2f), n = glm::normalize(glm::vec3(0.2f, 1.0f, 0.1f));
    // Stratified sphere quadrature of pdf(p, n, w).
    double sum = 0.0;
    const int nt = 1000, np = 1000;
    for (int i = 0; i < nt; ++i) {
      for (int j = 0; j < np; ++j) {
        const glm::vec3 w = sampleUniformSphere({(i + 0.5f) / nt, (j + 0.5f) / np});
        sum += light->pdf(p, n, w);
      }
    }
    EXPECT_NEAR(sum * 4.0 * M_PI / (static_cast<double>(nt) * np), 1.0, 0.02) << static_cast<int>(d.type);
  }
}

TEST(Lights, DistantDiskIrradiance) {
  // Radiance C / Omega over a cone of half-angle a: E = C pi sin^2(a) / (2 pi (1 - cos a)) = C (1 + cos a) / 2.
  LightDesc d;
  d.type = LightDesc::Type::Distant;
  d.direction = {0.0, 1.0, 0.0};
  d.angle = 30.0;
  d.intensity = 1.0;
  const auto light = makeLight(d);
  const double a = 15.0 * M_PI / 180.0;
  const double expected = (1.0 + std::cos(a)) / 2.0;
  EXPECT_NEAR(irradianceByLightSampling(*light, {}, {0, 1, 0}, 50000).x, expected, 2e-3);
  EXPECT_TRUE(light->isInfinite());
  d.angle = 0.0;
  EXPECT_TRUE(makeLight(d)->isDelta());
}

TEST(Lights, EnvironmentMappingRoundTripsAndSamplesTheBrightTexel) {
  const int w = 32, h = 16;
  std::vector<glm::vec3> px(w * h, glm::vec3(0.01f));
  px[5 * w + 20] = glm::vec3(1000.0f);  // one very bright texel
  const EnvironmentLight env(px, w, h, 30.0f);
  for (float u : {0.1f, 0.5f, 0.77f}) {
    for (float v : {0.2f, 0.5f, 0.9f}) {
      const glm::vec2 back = env.directionToUv(env.uvToDirection({u, v}));
      EXPECT_NEAR(back.x, u, 1e-5f);
      EXPECT_NEAR(back.y, v, 1e-5f);
    }
  }
  // Without rotation the image centre is -z and the top row is +y.
  const EnvironmentLight plain(px, w, h, 0.0f);
  const glm::vec3 centre = plain.uvToDirection({0.5f, 0.5f});
  EXPECT_NEAR(centre.z, -1.0f, 1e-6f);
  EXPECT_NEAR(plain.uvToDirection({0.3f, 0.0f}).y, 1.0f, 1e-6f);

  std::mt19937 rng(12);
  std::uniform_real_distribution<float> uni(0.0f, 1.0f);
  int bright = 0;
  const int count = 20000;
  for (int i = 0; i < count; ++i) {
    LightSample ls;
    ASSERT_TRUE(env.sample({}, {}, {uni(rng), uni(rng)}, ls));
    if (ls.radiance.x > 100.0f) ++bright;
    EXPECT_NEAR(ls.pdf, env.pdf({}, {}, ls.wi), 1e-3f * ls.pdf);
  }
  // Luminance x sin(theta) weights: the bright texel holds almost all of the mass.
  EXPECT_GT(bright, count * 95 / 100);
  // Stratified sphere quadrature of the pdf gives 1.
  double pdfIntegral = 0.0;
  const int n = 1000;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      pdfIntegral += env.pdf({}, {}, sampleUniformSphere({(i + 0.5f) / n, (j + 0.5f) / n}));
    }
  }
  EXPECT_NEAR(pdfIntegral * 4.0 * M_PI / (static_cast<double>(n) * n), 1.0, 0.01);
}

TEST(Lights, InvalidParametersAreReported) {
  LightDesc s;
  s.type = LightDesc::Type::Sphere;
  s.radius = 0.0;
  EXPECT_THROW(makeLight(s), std::runtime_error);
  LightDesc q;
  q.type = LightDesc::Type::Quad;
  q.edge1 = {1.0, 0.0, 0.0};
  q.edge2 = {2.0, 0.0, 0.0};
  EXPECT_THROW(makeLight(q), std::runtime_error);
  LightDesc e;
  e.type = LightDesc::Type::Environment;
  e.file = "/nonexistent/map.exr";
  EXPECT_THROW(makeLight(e), std::exception);
}

}  // namespace
}  // namespace ct
