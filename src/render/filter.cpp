#include "render/filter.h"

#include "render/sampling.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace ct {

namespace {
// Levels of the inverse table: a sample is two neighbouring reads and an interpolation per axis
// (measured: the guided search of a 2048-bin cdf it replaces took 7.5 % of a primary-ray
// render, being two chains of dependent reads into 24 KiB that traversal had evicted;
// this table is 8 KiB).
constexpr int kLevels = 2048;
// Bins of the quadrature the inverse is taken from, eight per level so that a level's
// offset is located within an eighth of its interval before the linear step.
constexpr int kQuadrature = 8 * kLevels;
}  // namespace

PixelFilter2D::PixelFilter2D(PixelFilter type, double radius)
    : m_type(type), m_radius(static_cast<float>(radius)) {
  if (!(m_radius > 0.0f)) {
    throw std::invalid_argument("film: filter radius must be positive, got " + std::to_string(radius));
  }
  if (m_type == PixelFilter::Box) return;
  // The cumulative integral by the midpoint rule, in double; then, walking it once,
  // the offset where it reaches each level, linear within the quadrature bin.
  std::vector<double> cdf(kQuadrature + 1, 0.0);
  for (int i = 0; i < kQuadrature; ++i) {
    const double x = ((i + 0.5) / kQuadrature * 2.0 - 1.0) * m_radius;
    cdf[i + 1] = cdf[i] + evaluate1D(static_cast<float>(x));
  }
  const double total = cdf[kQuadrature];
  m_inverse.resize(kLevels + 1);
  int bin = 0;
  for (int j = 0; j <= kLevels; ++j) {
    const double level = total * j / kLevels;
    while (bin < kQuadrature - 1 && cdf[bin + 1] <= level) ++bin;
    const double width = cdf[bin + 1] - cdf[bin];
    const double frac = width > 0.0 ? std::clamp((level - cdf[bin]) / width, 0.0, 1.0) : 0.0;
    m_inverse[j] = static_cast<float>(((bin + frac) / kQuadrature * 2.0 - 1.0) * m_radius);
  }
  m_inverse.front() = -m_radius;
  m_inverse.back() = m_radius;
}

float PixelFilter2D::evaluate1D(float x) const {
  const float ax = std::abs(x);
  if (ax > m_radius) return 0.0f;
  switch (m_type) {
    case PixelFilter::Box:
      return 1.0f;
    case PixelFilter::Gaussian: {
      const float sigma = m_radius / 3.0f;
      const auto g = [sigma](float v) { return std::exp(-v * v / (2.0f * sigma * sigma)); };
      return std::max(0.0f, g(ax) - g(m_radius));
    }
    case PixelFilter::BlackmanHarris: {
      // 4-term Blackman-Harris window w(n) = a0 - a1 cos(2 pi n) + a2 cos(4 pi n) - a3 cos(6 pi n),
      // n = (x + radius) / (2 radius) in [0, 1].
      const float n = (x + m_radius) / (2.0f * m_radius);
      const float c = 2.0f * kPi * n;
      return std::max(0.0f, 0.35875f - 0.48829f * std::cos(c) + 0.14128f * std::cos(2.0f * c) -
                                0.01168f * std::cos(3.0f * c));
    }
  }
  return 0.0f;
}

glm::vec2 PixelFilter2D::sample(glm::vec2 u, float& weight) const {
  if (m_type == PixelFilter::Box) {
    weight = 1.0f;
    return {(2.0f * u.x - 1.0f) * m_radius, (2.0f * u.y - 1.0f) * m_radius};
  }
  const auto sampleAxis = [this](float ui) {
    const float t = std::clamp(ui, 0.0f, 1.0f) * static_cast<float>(kLevels);
    const int j = std::min(static_cast<int>(t), kLevels - 1);
    const float lo = m_inverse[j], hi = m_inverse[j + 1];
    return lo + (t - static_cast<float>(j)) * (hi - lo);
  };
  const float x = sampleAxis(u.x);
  const float y = sampleAxis(u.y);
  // The filter used is the tabulated one, so the sample density is exactly
  // proportional to it and every sample has weight 1.
  weight = 1.0f;
  return {x, y};
}

}  // namespace ct
