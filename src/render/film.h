#pragma once
// The film: final per-pixel values (colour, alpha, variance of the mean, and
// the arbitrary output variables), plus the accumulator a pixel uses while
// its samples are traced. Pixels never share samples, so any tile order
// gives identical values.

#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace ct {

/// What one camera sample returns.
struct SampleResult {
  glm::vec3 radiance{0.0f};
  float alpha = 0.0f;          ///< 1 if the primary ray hit something (coverage)
  glm::vec3 normal{0.0f};      ///< world shading normal at the first hit (0 on a miss)
  glm::vec3 albedo{0.0f};      ///< base colour at the first hit (0 on a miss)
};

/// The values of one finished pixel.
struct PixelValue {
  glm::vec3 color{0.0f};
  float alpha = 0.0f;
  glm::vec3 variance{0.0f};  ///< variance of the pixel mean (estimated from its samples)
  glm::vec3 normal{0.0f};
  glm::vec3 albedo{0.0f};
  /// From one ray through the pixel centre: camera-space depth (inf on a miss),
  /// the curve index (-1 when not a curve) and the curve parameter t (0 when not a curve).
  float depth = std::numeric_limits<float>::infinity();
  float curveId = -1.0f;
  float curveParam = 0.0f;
};

/// Filter-weighted running sums of one pixel. Weighted mean mu = sum(w L) / sum(w);
/// its variance is estimated as n / (n - 1) * sum(w^2 (L - mu)^2) / (sum w)^2.
class PixelAccumulator {
 public:
  void add(const SampleResult& s, float weight);
  /// Back to no samples, so one accumulator serves many pixels.
  void reset();
  /// The pixel's colour, alpha, variance, normal and albedo (the centre-ray fields are left as they are).
  void resolve(PixelValue& out) const;

 private:
  double m_w = 0.0, m_w2 = 0.0;
  int m_n = 0;
  glm::dvec3 m_wL{0.0}, m_w2L{0.0}, m_w2L2{0.0};
  double m_wAlpha = 0.0;
  glm::dvec3 m_wNormal{0.0}, m_wAlbedo{0.0};
};

/// Raw storage for film pixels (allocateFilmStorage never returns null; it throws std::bad_alloc).
void* allocateFilmStorage(std::size_t bytes);
void freeFilmStorage(void* p);

/// The allocator of Film's pixels: films of 2 MiB and more go on transparent huge pages where
/// the OS offers them (Linux madvise). Touching a fresh film on 4 KiB pages costs one page fault
/// per 64 pixels; measured here: 44 ms for a 512x512 film (16 MiB) against 1.2 ms on huge
/// pages, while the 1 spp debug render of that film takes about 200 ms.
template <class T>
struct FilmAllocator {
  using value_type = T;
  FilmAllocator() = default;
  template <class U>
  FilmAllocator(const FilmAllocator<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(allocateFilmStorage(n * sizeof(T))); }
  void deallocate(T* p, std::size_t) { freeFilmStorage(p); }
  template <class U>
  bool operator==(const FilmAllocator<U>&) const { return true; }
};

/// A width x height grid of PixelValue, row 0 at the top.
class Film {
 public:
  Film(int width, int height);
  int width() const { return m_width; }
  int height() const { return m_height; }
  PixelValue& at(int x, int y) { return m_pixels[static_cast<std::size_t>(y) * m_width + x]; }
  const PixelValue& at(int x, int y) const { return m_pixels[static_cast<std::size_t>(y) * m_width + x]; }

 private:
  int m_width, m_height;
  std::vector<PixelValue, FilmAllocator<PixelValue>> m_pixels;
};

}  // namespace ct
