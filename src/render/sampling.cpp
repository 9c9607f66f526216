#include "render/sampling.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace ct {

glm::vec2 sampleConcentricDisk(glm::vec2 u) {
  const glm::vec2 o = 2.0f * u - glm::vec2(1.0f);
  if (o.x == 0.0f && o.y == 0.0f) return {0.0f, 0.0f};
  float r, theta;
  if (std::abs(o.x) > std::abs(o.y)) {
    r = o.x;
    theta = (kPi / 4.0f) * (o.y / o.x);
  } else {
    r = o.y;
    theta = kPi / 2.0f - (kPi / 4.0f) * (o.x / o.y);
  }
  return {r * std::cos(theta), r * std::sin(theta)};
}

glm::vec3 sampleCosineHemisphere(glm::vec2 u) {
  // Malley's method: project a uniform disk sample up onto the hemisphere.
  const glm::vec2 d = sampleConcentricDisk(u);
  const float z = std::sqrt(std::max(0.0f, 1.0f - d.x * d.x - d.y * d.y));
  return {d.x, d.y, z};
}

glm::vec3 sampleUniformSphere(glm::vec2 u) {
  const float z = 1.0f - 2.0f * u.x;
  const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
  const float phi = 2.0f * kPi * u.y;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

glm::vec3 sampleUniformCone(glm::vec2 u, float cosMax) {
  // cos(theta) uniform in [cosMax, 1] gives uniform solid angle.
  const float z = 1.0f - u.x * (1.0f - cosMax);
  const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
  const float phi = 2.0f * kPi * u.y;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

float coneSolidAngle(float cosMax) { return 2.0f * kPi * (1.0f - cosMax); }

Frame::Frame(const glm::vec3& normal) : n(normal) {
  const float sign = std::copysign(1.0f, n.z);
  const float a = -1.0f / (sign + n.z);
  const float b = n.x * n.y * a;
  s = {1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x};
  t = {b, sign + n.y * n.y * a, -n.y};
}

glm::vec3 Frame::toLocal(const glm::vec3& v) const { return {glm::dot(v, s), glm::dot(v, t), glm::dot(v, n)}; }

glm::vec3 Frame::toWorld(const glm::vec3& v) const { return v.x * s + v.y * t + v.z * n; }

Distribution1D::Distribution1D(std::vector<float> weights) : m_weights(std::move(weights)) {
  const std::size_t n = m_weights.size();
  m_cdf.assign(n + 1, 0.0f);
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    m_weights[i] = std::max(0.0f, std::isfinite(m_weights[i]) ? m_weights[i] : 0.0f);
    sum += m_weights[i];
  }
  m_mean = n > 0 ? static_cast<float>(sum / static_cast<double>(n)) : 0.0f;
  if (sum <= 0.0) {
    std::fill(m_weights.begin(), m_weights.end(), 1.0f);
    sum = static_cast<double>(n);
  }
  double run = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    run += m_weights[i];
    m_cdf[i + 1] = static_cast<float>(run / sum);
  }
  if (n > 0) m_cdf[n] = 1.0f;
}

float Distribution1D::sample(float u, float& pdf, int& bin) const {
  const int n = size();
  // First bin whose upper cdf exceeds u; empty bins have equal cdf ends and are skipped.
  const auto it = std::upper_bound(m_cdf.begin() + 1, m_cdf.end(), u);
  bin = std::clamp(static_cast<int>(it - m_cdf.begin()) - 1, 0, n - 1);
  const float lo = m_cdf[bin];
  const float width = m_cdf[bin + 1] - lo;
  const float frac = width > 0.0f ? (u - lo) / width : 0.5f;
  pdf = width * static_cast<float>(n);
  return std::min((static_cast<float>(bin) + std::clamp(frac, 0.0f, 1.0f)) / static_cast<float>(n),
                  0x1.fffffep-1f);
}

float Distribution1D::pdf(float x) const {
  const int n = size();
  const int bin = std::clamp(static_cast<int>(x * static_cast<float>(n)), 0, n - 1);
  return (m_cdf[bin + 1] - m_cdf[bin]) * static_cast<float>(n);
}

Distribution2D::Distribution2D(const std::vector<float>& weights, int width, int height) {
  std::vector<float> rowSums(height);
  m_rows.reserve(height);
  for (int y = 0; y < height; ++y) {
    std::vector<float> row(weights.begin() + static_cast<std::ptrdiff_t>(y) * width,
                           weights.begin() + static_cast<std::ptrdiff_t>(y + 1) * width);
    m_rows.emplace_back(std::move(row));
    rowSums[y] = m_rows.back().mean();
  }
  m_marginal = Distribution1D(std::move(rowSums));
}

glm::vec2 Distribution2D::sample(glm::vec2 u, float& pdf) const {
  float pdfV = 0.0f, pdfU = 0.0f;
  int row = 0, column = 0;
  const float v = m_marginal.sample(u.y, pdfV, row);
  const float x = m_rows[row].sample(u.x, pdfU, column);
  pdf = pdfU * pdfV;
  return {x, v};
}

float Distribution2D::pdf(glm::vec2 uv) const {
  const int h = m_marginal.size();
  const int row = std::clamp(static_cast<int>(uv.y * static_cast<float>(h)), 0, h - 1);
  return m_marginal.pdf(uv.y) * m_rows[row].pdf(uv.x);
}

}  // namespace ct
