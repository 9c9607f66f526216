#include "render/film.h"

#include <glm/geometric.hpp>

#include <algorithm>

namespace ct {

void PixelAccumulator::add(const SampleResult& s, float weight) {
  const double w = weight;
  const glm::dvec3 L(s.radiance);
  m_w += w;
  m_w2 += w * w;
  ++m_n;
  m_wL += w * L;
  m_w2L += w * w * L;
  m_w2L2 += w * w * L * L;
  m_wAlpha += w * s.alpha;
  m_wNormal += w * glm::dvec3(s.normal);
  m_wAlbedo += w * glm::dvec3(s.albedo);
}

void PixelAccumulator::resolve(PixelValue& out) const {
  if (m_n == 0 || m_w == 0.0) return;
  const glm::dvec3 mu = m_wL / m_w;
  out.color = glm::vec3(mu);
  out.alpha = static_cast<float>(m_wAlpha / m_w);
  out.albedo = glm::vec3(m_wAlbedo / m_w);
  const double len = glm::length(m_wNormal);
  out.normal = len > 0.0 ? glm::vec3(m_wNormal / len) : glm::vec3(0.0f);
  if (m_n > 1) {
    // sum w^2 (L - mu)^2 expanded into the running sums.
    const glm::dvec3 ss = m_w2L2 - 2.0 * mu * m_w2L + mu * mu * m_w2;
    const glm::dvec3 var = glm::max(ss, glm::dvec3(0.0)) / (m_w * m_w) * (m_n / (m_n - 1.0));
    out.variance = glm::vec3(var);
  } else {
    out.variance = glm::vec3(0.0f);
  }
}

Film::Film(int width, int height)
    : m_width(width), m_height(height), m_pixels(static_cast<std::size_t>(width) * height) {}

}  // namespace ct
