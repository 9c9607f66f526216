#include "render/filter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace ct {

namespace {
constexpr int kTableSize = 512;
}

PixelFilter2D::PixelFilter2D(PixelFilter type, double radius)
    : m_type(type), m_radius(type == PixelFilter::Box ? 0.5f : static_cast<float>(radius)) {
  if (!(m_radius > 0.0f)) {
    throw std::invalid_argument("film: filter radius must be positive, got " + std::to_string(radius));
  }
  if (m_type != PixelFilter::Box) {
    // Bin weights from the filter at bin centres; sampling the table and
    // dividing by its pdf leaves a weight that is constant up to the
    // variation of f inside a bin (tiny at 512 bins).
    std::vector<float> w(kTableSize);
    for (int i = 0; i < kTableSize; ++i) {
      const float x = ((static_cast<float>(i) + 0.5f) / kTableSize * 2.0f - 1.0f) * m_radius;
      w[i] = evaluate1D(x);
    }
    m_table = Distribution1D(std::move(w));
  }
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
    return {u.x - 0.5f, u.y - 0.5f};
  }
  float pdfX = 0.0f, pdfY = 0.0f;
  int bin = 0;
  const float x = (m_table.sample(u.x, pdfX, bin) * 2.0f - 1.0f) * m_radius;
  const float y = (m_table.sample(u.y, pdfY, bin) * 2.0f - 1.0f) * m_radius;
  // Density of x in pixel units is pdfX / (2 radius); normalise so that the
  // weight is 1 where the filter equals its tabulated value.
  const float pdf = pdfX * pdfY / (4.0f * m_radius * m_radius);
  const float norm = m_table.mean() * m_table.mean();  // (integral of f / (2 radius))^2
  weight = pdf > 0.0f ? evaluate1D(x) * evaluate1D(y) / (pdf * 4.0f * m_radius * m_radius * norm) : 0.0f;
  return {x, y};
}

}  // namespace ct
