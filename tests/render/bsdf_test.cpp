#include "render/bsdf.h"
#include "render/sampling.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace ct {
namespace {

MaterialDesc material(MaterialDesc::Type type, double roughness, Vec3 color = Vec3(1.0)) {
  MaterialDesc m;
  m.type = type;
  m.roughness = roughness;
  m.color = color;
  m.ior = 1.5;
  return m;
}

std::vector<MaterialDesc> testMaterials() {
  return {material(MaterialDesc::Type::Diffuse, 0.3),      material(MaterialDesc::Type::Conductor, 0.2),
          material(MaterialDesc::Type::Conductor, 0.7),    material(MaterialDesc::Type::Plastic, 0.15),
          material(MaterialDesc::Type::Plastic, 0.6),      material(MaterialDesc::Type::Conductor, 0.4, Vec3(0.9, 0.6, 0.3))};
}

glm::vec3 directionAt(float cosTheta, float phi) {
  const float s = std::sqrt(1.0f - cosTheta * cosTheta);
  return {s * std::cos(phi), s * std::sin(phi), cosTheta};
}

TEST(Microfacet, GgxNormalsIntegrateToOne) {
  // int D(h) cos(theta_h) dh = 1 and int D_visible(h) dh = 1, by uniform hemisphere quadrature.
  for (float alpha : {0.1f, 0.3f, 0.8f}) {
    const GgxDistribution ggx(alpha);
    const glm::vec3 wo = directionAt(0.6f, 0.4f);
    double sumD = 0.0, sumV = 0.0;
    const int nt = 4000, np = 64;
    for (int i = 0; i < nt; ++i) {
      // cos(theta) = 1 - ((i + 0.5) / nt)^2 concentrates nodes near the pole where D peaks.
      const double s = (i + 0.5) / nt;
      const double c = 1.0 - s * s;
      const double dc = 2.0 * s / nt;
      for (int j = 0; j < np; ++j) {
        const glm::vec3 h = directionAt(static_cast<float>(c), static_cast<float>(2.0 * M_PI * (j + 0.5) / np));
        const double dOmega = dc * 2.0 * M_PI / np;
        sumD += ggx.d(h) * h.z * dOmega;
        sumV += ggx.visibleNormalPdf(wo, h) * dOmega;
      }
    }
    EXPECT_NEAR(sumD, 1.0, 0.01) << alpha;
    EXPECT_NEAR(sumV, 1.0, 0.01) << alpha;
  }
}

TEST(Microfacet, FresnelAtNormalIncidence) {
  EXPECT_NEAR(fresnelDielectric(1.0f, 1.5f), 0.04f, 1e-6f);  // ((n - 1) / (n + 1))^2
  EXPECT_NEAR(fresnelDielectric(0.0f, 1.5f), 1.0f, 1e-6f);
  EXPECT_NEAR(fresnelSchlick(glm::vec3(0.5f), 1.0f).x, 0.5f, 1e-7f);
}

TEST(Bsdf, Reciprocity) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (const MaterialDesc& m : testMaterials()) {
    const Bsdf bsdf(m);
    for (int i = 0; i < 200; ++i) {
      const glm::vec3 a = sampleCosineHemisphere({u(rng), u(rng)});
      const glm::vec3 b = sampleCosineHemisphere({u(rng), u(rng)});
      const glm::vec3 fab = bsdf.eval(a, b), fba = bsdf.eval(b, a);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(fab[k], fba[k], 1e-4f * (1.0f + fab[k]));
    }
  }
}

/// Directional albedo int f(wo, wi) cos dwi by stratified uniform hemisphere sampling
/// (independent of the BSDF's own sampling routine).
glm::dvec3 albedoUniform(const Bsdf& bsdf, const glm::vec3& wo, int n = 600) {
  glm::dvec3 sum(0.0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const float c = (static_cast<float>(i) + 0.5f) / static_cast<float>(n);  // cos uniform = uniform solid angle
      const float phi = 2.0f * kPi * (static_cast<float>(j) + 0.5f) / static_cast<float>(n);
      const glm::vec3 wi = directionAt(c, phi);
      sum += glm::dvec3(bsdf.eval(wo, wi)) * static_cast<double>(wi.z);
    }
  }
  return sum * (2.0 * M_PI / (static_cast<double>(n) * n));
}

TEST(Bsdf, EnergyConservation) {
  for (const MaterialDesc& m : testMaterials()) {
    const Bsdf bsdf(m);
    for (float cosO : {0.95f, 0.6f, 0.25f}) {
      const glm::dvec3 a = albedoUniform(bsdf, directionAt(cosO, 1.0f));
      for (int k = 0; k < 3; ++k) EXPECT_LE(a[k], 1.01) << static_cast<int>(m.type) << " cos " << cosO;
    }
  }
  // A white Lambertian reflects everything, a smooth white mirror nearly everything.
  EXPECT_NEAR(albedoUniform(Bsdf(material(MaterialDesc::Type::Diffuse, 0.0)), directionAt(0.7f, 0.0f)).x, 1.0,
              1e-3);
  EXPECT_GT(albedoUniform(Bsdf(material(MaterialDesc::Type::Conductor, 0.5)), directionAt(0.9f, 0.0f)).x, 0.9);
}

TEST(Bsdf, SamplingPdfIntegratesToTheSuccessRate) {
  // The pdf integrated over the upper hemisphere equals the probability that sample()
  // returns a direction there (some microfacet reflections go below the horizon).
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (const MaterialDesc& m : testMaterials()) {
    const Bsdf bsdf(m);
    const glm::vec3 wo = directionAt(0.5f, 2.0f);
    double integral = 0.0;
    const int n = 300;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        // Nodes dense near the pole for the sharp lobes: cos = 1 - s^2.
        const double s = (i + 0.5) / n;
        const glm::vec3 wi = directionAt(static_cast<float>(1.0 - s * s), 2.0f * kPi * (j + 0.5f) / n);
        integral += bsdf.pdf(wo, wi) * (2.0 * s / n) * (2.0 * M_PI / n);
      }
    }
    int ok = 0;
    const int trials = 100000;
    BsdfSample bs;
    for (int i = 0; i < trials; ++i) ok += bsdf.sample(wo, u(rng), {u(rng), u(rng)}, bs) ? 1 : 0;
    const double rate = static_cast<double>(ok) / trials;
    EXPECT_NEAR(integral, rate, 0.015) << static_cast<int>(m.type) << " roughness " << m.roughness;
    EXPECT_LE(integral, 1.01);
  }
}

TEST(Bsdf, SampledEstimateMatchesUniformAlbedo) {
  // E[f cos / pdf] over sample() must equal the albedo from uniform quadrature, which checks
  // that sample(), pdf() and eval() agree with each other.
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (const MaterialDesc& m : testMaterials()) {
    const Bsdf bsdf(m);
    const glm::vec3 wo = directionAt(0.8f, 0.3f);
    const glm::dvec3 reference = albedoUniform(bsdf, wo);
    glm::dvec3 sum(0.0);
    const int trials = 200000;
    for (int i = 0; i < trials; ++i) {
      BsdfSample bs;
      if (!bsdf.sample(wo, u(rng), {u(rng), u(rng)}, bs)) continue;
      sum += glm::dvec3(bs.f) * static_cast<double>(bs.wi.z / bs.pdf);
      // The returned value and pdf are eval() and pdf() at the returned direction.
      ASSERT_NEAR(bs.pdf, bsdf.pdf(wo, bs.wi), 1e-4f * bs.pdf);
    }
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(sum[k] / trials, reference[k], 0.01 + 0.01 * reference[k])
          << static_cast<int>(m.type) << " roughness " << m.roughness;
    }
  }
}

TEST(Bsdf, EmissiveReflectsNothingAndEmitsColorTimesStrength) {
  MaterialDesc m;
  m.type = MaterialDesc::Type::Emissive;
  m.color = Vec3(1.0, 0.5, 0.25);
  m.emission = 4.0;
  const Bsdf b(m);
  EXPECT_TRUE(b.isEmissive());
  EXPECT_EQ(b.emission(), glm::vec3(4.0f, 2.0f, 1.0f));
  BsdfSample s;
  EXPECT_FALSE(b.sample({0, 0, 1}, 0.5f, {0.5f, 0.5f}, s));
  EXPECT_EQ(b.eval({0, 0, 1}, {0, 0, 1}), glm::vec3(0.0f));
}

}  // namespace
}  // namespace ct
