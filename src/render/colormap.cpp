#include "render/colormap.h"

#include "render/sampler.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace ct {

float srgbToLinear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

float linearToSrgb(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

glm::vec3 viridis(float x) {
  // Display (sRGB) key colours at x = 0, 1/8, ..., 1, read off the viridis map.
  static constexpr std::array<std::array<float, 3>, 9> keys{{
      {0.267f, 0.005f, 0.329f},
      {0.283f, 0.141f, 0.458f},
      {0.254f, 0.265f, 0.530f},
      {0.207f, 0.372f, 0.553f},
      {0.164f, 0.471f, 0.558f},
      {0.128f, 0.567f, 0.551f},
      {0.135f, 0.659f, 0.518f},
      {0.267f, 0.749f, 0.441f},
      {0.993f, 0.906f, 0.144f},
  }};
  // The real map bends through yellow-green near the top; one extra key keeps that shape.
  static constexpr std::array<float, 3> key95{0.741f, 0.873f, 0.150f};
  x = std::clamp(std::isfinite(x) ? x : 0.0f, 0.0f, 1.0f);
  std::array<float, 3> a, b;
  float f;
  if (x < 0.875f) {
    const float s = x * 8.0f;
    const int i = std::min(static_cast<int>(s), 6);
    a = keys[i];
    b = keys[i + 1];
    f = s - static_cast<float>(i);
  } else if (x < 0.95f) {
    a = keys[7];
    b = key95;
    f = (x - 0.875f) / 0.075f;
  } else {
    a = key95;
    b = keys[8];
    f = (x - 0.95f) / 0.05f;
  }
  glm::vec3 c;
  for (int k = 0; k < 3; ++k) c[k] = srgbToLinear(a[k] + (b[k] - a[k]) * f);
  return c;
}

glm::vec3 idColor(std::uint32_t id) {
  // Hue from the golden-ratio sequence (well spread for consecutive ids), lightly
  // jittered by a hash; saturation and value fixed so every id reads clearly.
  const std::uint64_t h = mix64(id + 0x1234567ULL);
  float hue = std::fmod(static_cast<float>(id) * 0.618034f + static_cast<float>(h & 0xff) / 2560.0f, 1.0f);
  const float s = 0.75f, v = 0.9f;
  const float hh = hue * 6.0f;
  const int sector = static_cast<int>(hh) % 6;
  const float f = hh - std::floor(hh);
  const float p = v * (1.0f - s), q = v * (1.0f - s * f), t = v * (1.0f - s * (1.0f - f));
  glm::vec3 c;
  switch (sector) {
    case 0: c = {v, t, p}; break;
    case 1: c = {q, v, p}; break;
    case 2: c = {p, v, t}; break;
    case 3: c = {p, q, v}; break;
    case 4: c = {t, p, v}; break;
    default: c = {v, p, q}; break;
  }
  return {srgbToLinear(c.x), srgbToLinear(c.y), srgbToLinear(c.z)};
}

}  // namespace ct
