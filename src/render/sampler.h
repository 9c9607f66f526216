#pragma once
// Deterministic per-pixel random numbers. Every value is a pure function of
// (seed, pixel x, pixel y, sample index, dimension), so an image does not
// depend on the thread count or on the order in which tiles are rendered.
//
// Construction: consecutive dimensions are taken in pairs. Each pair is a
// 2D Sobol (0,2)-sequence (van der Corput in x, Sobol's second dimension in
// y), Owen-scrambled with a seed hashed from (seed, pixel, pair index); the
// sample index is itself shuffled by a nested scramble so that pairs are
// decorrelated from each other. This is the hash-based Owen scrambling of
// Burley, "Practical Hash-based Owen Scrambling", JCGT 2020.

#include <glm/vec2.hpp>

#include <cstdint>

namespace ct {

/// 64-bit finaliser with full avalanche (splitmix64's mixing step).
std::uint64_t mix64(std::uint64_t x);

/// 32-bit finaliser with good avalanche.
std::uint32_t mix32(std::uint32_t x);

/// Hash of several values, order-sensitive.
std::uint64_t hashValues(std::uint64_t a, std::uint64_t b, std::uint64_t c = 0, std::uint64_t d = 0);

/// Bits of v in reverse order (bit 0 <-> bit 31).
std::uint32_t reverseBits32(std::uint32_t v);

/// Nested uniform (Owen) scramble of a 32-bit fixed-point fraction: bit k is
/// flipped by a function of the seed and the bits more significant than k.
std::uint32_t owenScramble(std::uint32_t v, std::uint32_t seed);

/// Sobol's second dimension as a 32-bit fixed-point fraction (generator matrix = Pascal matrix mod 2).
std::uint32_t sobolDim1(std::uint32_t index);

/// A 32-bit fixed-point fraction as a float in [0, 1) (keeps the top 24 bits, so never 1).
float toUnitFloat(std::uint32_t v);

/// The random stream of one pixel sample. Cheap to construct; not shared between threads.
class PixelSampler {
 public:
  PixelSampler(std::uint64_t seed, int x, int y, int sampleIndex);

  /// The part of the stream's key shared by every sample of pixel (x, y): a hash worth
  /// computing once per pixel rather than once per sample.
  struct PixelKey {
    std::uint64_t value;
  };
  static PixelKey pixelKey(std::uint64_t seed, int x, int y);
  /// The same stream as PixelSampler(seed, x, y, sampleIndex) for key = pixelKey(seed, x, y).
  PixelSampler(PixelKey key, int sampleIndex) : m_pixelKey(key.value), m_index(static_cast<std::uint32_t>(sampleIndex)) {}

  /// Next dimension, in [0, 1).
  float next1D();
  /// Next two dimensions, stratified together, in [0, 1)^2.
  glm::vec2 next2D();
  /// Consumes two dimensions without computing them (what next2D would have used); returns (0.5, 0.5).
  glm::vec2 skip2D() {
    m_dimension += 2;
    return {0.5f, 0.5f};
  }
  /// Number of dimensions consumed so far.
  int dimension() const { return static_cast<int>(m_dimension); }

 private:
  std::uint64_t m_pixelKey;
  std::uint32_t m_index;
  std::uint32_t m_dimension = 0;
};

}  // namespace ct
