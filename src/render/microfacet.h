#pragma once
// GGX (Trowbridge-Reitz) microfacet distribution with Smith masking and
// visible-normal sampling, and the Fresnel terms the materials use. All
// directions are in the local shading frame (normal = +z).

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace ct {

/// Isotropic GGX with roughness parameter alpha (>= 1e-4).
class GgxDistribution {
 public:
  explicit GgxDistribution(float alpha);
  float alpha() const { return m_alpha; }
  /// Normal distribution D(h) = alpha^2 / (pi (cos^2 (alpha^2 - 1) + 1)^2); integrates cos(h) D(h) to 1.
  float d(const glm::vec3& h) const;
  /// Smith's Lambda(v) = (sqrt(1 + alpha^2 tan^2) - 1) / 2.
  float lambda(const glm::vec3& v) const;
  /// Masking G1(v) = 1 / (1 + Lambda(v)).
  float g1(const glm::vec3& v) const { return 1.0f / (1.0f + lambda(v)); }
  /// Height-correlated masking-shadowing G2 = 1 / (1 + Lambda(o) + Lambda(i)).
  float g2(const glm::vec3& wo, const glm::vec3& wi) const { return 1.0f / (1.0f + lambda(wo) + lambda(wi)); }
  /// A microfacet normal drawn from the distribution of normals visible from wo (wo.z > 0)
  /// (Heitz 2018, "Sampling the GGX Distribution of Visible Normals").
  glm::vec3 sampleVisibleNormal(const glm::vec3& wo, glm::vec2 u) const;
  /// Density of sampleVisibleNormal: G1(wo) max(0, wo.h) D(h) / wo.z.
  float visibleNormalPdf(const glm::vec3& wo, const glm::vec3& h) const;

 private:
  float m_alpha;
};

/// Schlick's approximation F0 + (1 - F0)(1 - cos)^5, per channel (used with F0 = the conductor colour).
glm::vec3 fresnelSchlick(const glm::vec3& f0, float cosTheta);

/// Unpolarised Fresnel reflectance of a dielectric interface, light arriving from the outside
/// (index 1) onto a medium of index ior; cosTheta >= 0.
float fresnelDielectric(float cosTheta, float ior);

}  // namespace ct
