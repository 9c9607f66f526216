#include "render/microfacet.h"

#include "render/sampling.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace ct {

GgxDistribution::GgxDistribution(float alpha) : m_alpha(std::max(alpha, 1e-4f)) {}

float GgxDistribution::d(const glm::vec3& h) const {
  const float cos2 = h.z * h.z;
  if (h.z <= 0.0f) return 0.0f;
  const float a2 = m_alpha * m_alpha;
  const float denom = cos2 * (a2 - 1.0f) + 1.0f;
  return a2 / (kPi * denom * denom);
}

float GgxDistribution::lambda(const glm::vec3& v) const {
  const float cos2 = v.z * v.z;
  if (cos2 <= 0.0f) return 1e30f;  // grazing: fully masked
  const float sin2 = std::max(0.0f, 1.0f - cos2);
  const float tan2 = sin2 / cos2;
  return 0.5f * (std::sqrt(1.0f + m_alpha * m_alpha * tan2) - 1.0f);
}

glm::vec3 GgxDistribution::sampleVisibleNormal(const glm::vec3& wo, glm::vec2 u) const {
  // Stretch to the hemisphere configuration (alpha = 1), sample the projected
  // disk of visible normals, warp the half disk facing away, unstretch.
  const glm::vec3 vh = glm::normalize(glm::vec3(m_alpha * wo.x, m_alpha * wo.y, wo.z));
  const float lensq = vh.x * vh.x + vh.y * vh.y;
  const glm::vec3 t1 = lensq > 0.0f ? glm::vec3(-vh.y, vh.x, 0.0f) / std::sqrt(lensq) : glm::vec3(1, 0, 0);
  const glm::vec3 t2 = glm::cross(vh, t1);
  const float r = std::sqrt(u.x);
  const float phi = 2.0f * kPi * u.y;
  const float p1 = r * std::cos(phi);
  float p2 = r * std::sin(phi);
  const float s = 0.5f * (1.0f + vh.z);
  p2 = (1.0f - s) * std::sqrt(std::max(0.0f, 1.0f - p1 * p1)) + s * p2;
  const glm::vec3 nh = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0f, 1.0f - p1 * p1 - p2 * p2)) * vh;
  return glm::normalize(glm::vec3(m_alpha * nh.x, m_alpha * nh.y, std::max(1e-7f, nh.z)));
}

float GgxDistribution::visibleNormalPdf(const glm::vec3& wo, const glm::vec3& h) const {
  if (wo.z <= 0.0f) return 0.0f;
  return g1(wo) * std::max(0.0f, glm::dot(wo, h)) * d(h) / wo.z;
}

glm::vec3 fresnelSchlick(const glm::vec3& f0, float cosTheta) {
  const float m = std::clamp(1.0f - cosTheta, 0.0f, 1.0f);
  const float m5 = (m * m) * (m * m) * m;
  return f0 + (glm::vec3(1.0f) - f0) * m5;
}

float fresnelDielectric(float cosTheta, float ior) {
  cosTheta = std::clamp(cosTheta, 0.0f, 1.0f);
  const float sin2t = (1.0f - cosTheta * cosTheta) / (ior * ior);
  if (sin2t >= 1.0f) return 1.0f;  // total internal reflection (only for ior < 1)
  const float cosT = std::sqrt(1.0f - sin2t);
  const float rs = (cosTheta - ior * cosT) / (cosTheta + ior * cosT);
  const float rp = (ior * cosTheta - cosT) / (ior * cosTheta + cosT);
  return 0.5f * (rs * rs + rp * rp);
}

}  // namespace ct
