// Coverage classes; see pixel_classes.h.
#include "image/pixel_classes.h"

#include "curves/check.h"

#include <cmath>

namespace ct {

namespace {

struct Coverage {
  std::vector<std::uint8_t> hit;
  std::vector<std::uint8_t> full;
  std::vector<float> id;  ///< ID value (or 0 for alpha coverage), for ID boundaries
};

Coverage coverageOf(const Image& img, int channel, const CoverageSource& s) {
  const std::size_t n = static_cast<std::size_t>(img.width) * img.height;
  Coverage c{std::vector<std::uint8_t>(n), std::vector<std::uint8_t>(n),
             std::vector<float>(n, 0.0f)};
  for (std::size_t i = 0; i < n; ++i) {
    const float v = img.pixels[i * img.channels.size() + static_cast<std::size_t>(channel)];
    if (s.isId) {
      c.hit[i] = !(v == s.backgroundId) && !std::isnan(v);
      c.full[i] = c.hit[i];
      c.id[i] = v;
    } else {
      // Alpha: a pixel is hit when anything covers it, fully covered when alpha reaches 1
      // (within half-float rounding).
      c.hit[i] = v > 0.0f;
      c.full[i] = v >= 1.0f - 1e-3f;
    }
  }
  return c;
}

}  // namespace

PixelClassification classifyPixels(const Image& a, const Image& b, const CoverageSource& source,
                                   const std::vector<std::uint8_t>& include) {
  CT_CHECK(a.width == b.width && a.height == b.height);
  CT_CHECK(source.channelA >= 0 && source.channelB >= 0);
  const int w = a.width, h = a.height;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  const Coverage ca = coverageOf(a, source.channelA, source);
  const Coverage cb = coverageOf(b, source.channelB, source);
  PixelClassification r;
  r.classes.assign(n, static_cast<std::uint8_t>(PixelClass::Excluded));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      if (!include.empty() && !include[i]) continue;
      if (ca.hit[i] && !cb.hit[i]) ++r.hitToMiss;
      if (!ca.hit[i] && cb.hit[i]) ++r.missToHit;
      if (!ca.hit[i] && !cb.hit[i]) {
        r.classes[i] = static_cast<std::uint8_t>(PixelClass::Background);
        continue;
      }
      // Edge: partial or changed coverage here, or a neighbour (8-connected) whose
      // coverage or ID differs from this pixel's in either image.
      bool edge = !ca.full[i] || !cb.full[i] || ca.hit[i] != cb.hit[i];
      for (int dy = -1; dy <= 1 && !edge; ++dy) {
        for (int dx = -1; dx <= 1 && !edge; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
          const std::size_t j = static_cast<std::size_t>(ny) * w + nx;
          edge = ca.hit[j] != ca.hit[i] || cb.hit[j] != cb.hit[i] ||
                 (source.isId && (ca.id[j] != ca.id[i] || cb.id[j] != cb.id[i]));
        }
      }
      r.classes[i] = static_cast<std::uint8_t>(edge ? PixelClass::Edge : PixelClass::Interior);
    }
  }
  return r;
}

}  // namespace ct
