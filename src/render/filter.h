#pragma once
// Pixel reconstruction filters, used by filter importance sampling: each
// pixel draws its own sample positions from the filter's shape around its
// centre, so a pixel's value depends only on its own samples (deterministic
// for any tiling) and no splatting into neighbours is needed.

#include "scene/scene_desc.h"

#include <glm/vec2.hpp>

#include <vector>

namespace ct {

/// A separable, non-negative filter f(x) f(y) on [-radius, radius]^2 (pixels).
class PixelFilter2D {
 public:
  /// radius in pixels (the scene format's default is 0.5 for box, 1.5 otherwise); the Gaussian
  /// has sigma = radius / 3 and is shifted
  /// down to reach 0 at the radius; Blackman-Harris is the 4-term window spanning [-radius, radius].
  PixelFilter2D(PixelFilter type, double radius);

  /// 1D filter value at offset x (pixels).
  float evaluate1D(float x) const;
  float evaluate(glm::vec2 offset) const { return evaluate1D(offset.x) * evaluate1D(offset.y); }

  /// Offset from the pixel centre distributed like the filter. The filter is applied in
  /// its tabulated form: per axis, the inverse of its cumulative integral at 2048 equally
  /// spaced levels, interpolated linearly in between. That is a density which is constant
  /// over each of 2048 intervals of equal mass, which no image can tell from the exact
  /// curve. Its samples all have weight 1: a pixel is the plain mean of its samples. Kept
  /// as an out-parameter for filters that would need weights.
  glm::vec2 sample(glm::vec2 u, float& weight) const;

  float radius() const { return m_radius; }
  PixelFilter type() const { return m_type; }

 private:
  PixelFilter m_type;
  float m_radius;
  /// m_inverse[j]: the offset (pixels) below which the 1D filter holds the fraction
  /// j / (size - 1) of its integral; empty for the box, which is sampled in closed form.
  std::vector<float> m_inverse;
};

}  // namespace ct
