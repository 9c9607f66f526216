#include "render/film.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cstdlib>
#include <new>

#ifdef __linux__
#include <sys/mman.h>
#endif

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

void PixelAccumulator::reset() {
  // Member by member: assigning a fresh accumulator instead makes GCC build it on the
  // stack and copy it, with store-forwarding stalls (measured at ~3% of a primary-ray render).
  m_w = m_w2 = 0.0;
  m_n = 0;
  m_wL = m_w2L = m_w2L2 = glm::dvec3(0.0);
  m_wAlpha = 0.0;
  m_wNormal = m_wAlbedo = glm::dvec3(0.0);
}

void PixelAccumulator::resolve(PixelValue& out) const {
  if (m_n == 0 || m_w == 0.0) return;
  // One division for the means, which runs once a pixel.
  const double inv = 1.0 / m_w;
  const glm::dvec3 mu = m_wL * inv;
  out.color = glm::vec3(mu);
  out.alpha = static_cast<float>(m_wAlpha * inv);
  out.albedo = glm::vec3(m_wAlbedo * inv);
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

void* allocateFilmStorage(std::size_t bytes) {
  constexpr std::size_t kHugePage = std::size_t{2} << 20;
  void* p = nullptr;
  if (bytes >= kHugePage) {
    const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    p = std::aligned_alloc(kHugePage, rounded);
#ifdef __linux__
    // Only a hint: where it fails or THP is off, the film simply stays on small pages.
    if (p) madvise(p, rounded, MADV_HUGEPAGE);
#endif
  } else {
    p = std::malloc(std::max<std::size_t>(bytes, 1));
  }
  if (!p) throw std::bad_alloc();
  return p;
}

void freeFilmStorage(void* p) { std::free(p); }

Film::Film(int width, int height)
    : m_width(width), m_height(height), m_pixels(static_cast<std::size_t>(width) * height) {}

}  // namespace ct
