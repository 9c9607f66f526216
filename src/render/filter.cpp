#include "render/filter.h"

#include "render/sampling.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace ct {

namespace {
constexpr int kTableSize = 2048;  // bins of the tabulated filter
// Entries of the guide table. The level interval of a uniform u holds on average
// 1 + kTableSize / kGuideSize candidate bins (the sum over bins of
// p_i (1 + 1 / (kGuideSize p_i))), so with four entries per bin a sample
// mostly needs one comparison instead of a binary search whose branches
// mispredict (measured: 51 ns -> 13 ns per 2D sample; the tables take 24 KiB).
constexpr int kGuideSize = 4 * kTableSize;
static_assert(kTableSize <= 65536, "guide entries are 16-bit bin indices");
}

PixelFilter2D::PixelFilter2D(PixelFilter type, double radius)
    : m_type(type), m_radius(static_cast<float>(radius)) {
  if (!(m_radius > 0.0f)) {
    throw std::invalid_argument("film: filter radius must be positive, got " + std::to_string(radius));
  }
  if (m_type != PixelFilter::Box) {
    // Tabulate f finely and accumulate it; the guide table jumps straight to
    // the bin of a level so sampling costs a lookup and a short scan.
    std::vector<double> w(kTableSize);
    double sum = 0.0;
    for (int i = 0; i < kTableSize; ++i) {
      const float x = ((static_cast<float>(i) + 0.5f) / kTableSize * 2.0f - 1.0f) * m_radius;
      w[i] = evaluate1D(x);
      sum += w[i];
    }
    m_cdf.assign(kTableSize + 1, 0.0f);
    double run = 0.0;
    for (int i = 0; i < kTableSize; ++i) {
      run += w[i];
      m_cdf[i + 1] = static_cast<float>(run / sum);
    }
    m_cdf[kTableSize] = 1.0f;
    m_guide.resize(kGuideSize + 1);
    int bin = 0;
    for (int j = 0; j <= kGuideSize; ++j) {
      const float level = static_cast<float>(j) / kGuideSize;
      while (bin < kTableSize - 1 && m_cdf[bin + 1] <= level) ++bin;
      m_guide[j] = static_cast<std::uint16_t>(bin);
    }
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
    return {(2.0f * u.x - 1.0f) * m_radius, (2.0f * u.y - 1.0f) * m_radius};
  }
  // Per axis: find the last bin i with cdf[i] <= u (the bin whose cdf interval
  // holds u), place x linearly inside it.
  const auto sampleAxis = [this](float ui) {
    // The bin lies between the guide entries of this level and the next (both
    // at most kTableSize - 1); the cdf is non-decreasing, so a forward scan
    // finds it. The first step is written without a branch since whether it
    // is taken is unpredictable; further steps are rare.
    const int j = std::min(static_cast<int>(ui * kGuideSize), kGuideSize - 1);
    int i = m_guide[j];
    const int last = m_guide[j + 1];
    i += static_cast<int>((i < last) & (m_cdf[i + 1] <= ui));
    while (i < last && m_cdf[i + 1] <= ui) ++i;
    const float lo = m_cdf[i], width = m_cdf[i + 1] - lo;
    const float frac = width > 0.0f ? std::clamp((ui - lo) / width, 0.0f, 1.0f) : 0.5f;
    return ((static_cast<float>(i) + frac) / kTableSize * 2.0f - 1.0f) * m_radius;
  };
  const float x = sampleAxis(u.x);
  const float y = sampleAxis(u.y);
  // The filter used is the tabulated one, so the sample density is exactly
  // proportional to it and every sample has weight 1.
  weight = 1.0f;
  return {x, y};
}

}  // namespace ct
