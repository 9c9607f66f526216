#include "render/sampler.h"

namespace ct {

std::uint64_t mix64(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  x ^= x >> 31;
  return x;
}

std::uint32_t mix32(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

std::uint64_t hashValues(std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t d) {
  // Each step mixes the running state with the next value and a distinct odd
  // constant, so permuted arguments give different hashes.
  std::uint64_t h = mix64(a + 0x9e3779b97f4a7c15ULL);
  h = mix64(h ^ (b + 0xd1b54a32d192ed03ULL));
  h = mix64(h ^ (c + 0x8cb92ba72f3d8dd7ULL));
  h = mix64(h ^ (d + 0xabc98388fb8fac03ULL));
  return h;
}

std::uint32_t reverseBits32(std::uint32_t v) {
  v = ((v >> 1) & 0x55555555u) | ((v & 0x55555555u) << 1);
  v = ((v >> 2) & 0x33333333u) | ((v & 0x33333333u) << 2);
  v = ((v >> 4) & 0x0f0f0f0fu) | ((v & 0x0f0f0f0fu) << 4);
  v = ((v >> 8) & 0x00ff00ffu) | ((v & 0x00ff00ffu) << 8);
  return (v >> 16) | (v << 16);
}

namespace {

/// The scramble in bit-reversed space: adding a value and xoring with v times an
/// even constant only ever lets lower bits influence higher ones.
std::uint32_t reversedScramble(std::uint32_t v, std::uint32_t seed) {
  v += seed;
  v ^= v * 0x6c50b47cu;
  v ^= v * 0xb82f1e52u;
  v ^= v * 0xc7afe638u;
  v ^= v * 0x8d22f6e6u;
  return v;
}

}  // namespace

std::uint32_t owenScramble(std::uint32_t v, std::uint32_t seed) {
  // In bit-reversed order the most significant digit becomes bit 0, so after
  // reversing back each digit is permuted depending only on the digits above
  // it: a nested uniform scramble.
  return reverseBits32(reversedScramble(reverseBits32(v), seed));
}

namespace {

/// XOR of the direction numbers selected by one byte of the index, for each of the
/// four bytes; `reversed` holds the same values bit-reversed.
struct SobolDim1Tables {
  std::uint32_t table[4][256];
  std::uint32_t reversed[4][256];
  SobolDim1Tables() {
    // Direction numbers of the second Sobol dimension: v_0 = 2^31, v_{k+1} = v_k ^ (v_k >> 1).
    std::uint32_t v[32];
    v[0] = 1u << 31;
    for (int k = 1; k < 32; ++k) v[k] = v[k - 1] ^ (v[k - 1] >> 1);
    for (int b = 0; b < 4; ++b) {
      for (std::uint32_t byte = 0; byte < 256; ++byte) {
        std::uint32_t r = 0;
        for (int bit = 0; bit < 8; ++bit) {
          if (byte & (1u << bit)) r ^= v[8 * b + bit];
        }
        table[b][byte] = r;
        reversed[b][byte] = reverseBits32(r);
      }
    }
  }
};

const SobolDim1Tables kSobolDim1;

std::uint32_t sobolDim1Reversed(std::uint32_t index) {
  return kSobolDim1.reversed[0][index & 0xffu] ^ kSobolDim1.reversed[1][(index >> 8) & 0xffu] ^
         kSobolDim1.reversed[2][(index >> 16) & 0xffu] ^ kSobolDim1.reversed[3][index >> 24];
}

}  // namespace

std::uint32_t sobolDim1(std::uint32_t index) {
  // The scrambled indices have all 32 bits in use, so a bytewise table beats the bit loop.
  return kSobolDim1.table[0][index & 0xffu] ^ kSobolDim1.table[1][(index >> 8) & 0xffu] ^
         kSobolDim1.table[2][(index >> 16) & 0xffu] ^ kSobolDim1.table[3][index >> 24];
}

float toUnitFloat(std::uint32_t v) { return static_cast<float>(v >> 8) * 0x1.0p-24f; }

PixelSampler::PixelKey PixelSampler::pixelKey(std::uint64_t seed, int x, int y) {
  return {hashValues(seed, static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y), 0x5a3f)};
}

PixelSampler::PixelSampler(std::uint64_t seed, int x, int y, int sampleIndex)
    : PixelSampler(pixelKey(seed, x, y), sampleIndex) {}

glm::vec2 PixelSampler::next2D() {
  // One avalanche per dimension pair is enough: the pixel key is already well mixed.
  const std::uint64_t h = mix64(m_pixelKey ^ (0x9e3779b97f4a7c15ULL * (m_dimension + 1)));
  m_dimension += 2;
  const auto shuffleSeed = static_cast<std::uint32_t>(h);
  const auto seedX = static_cast<std::uint32_t>(h >> 32);
  const std::uint32_t seedY = mix32(seedX ^ 0x6a09e667u);
  // Scrambling the index as a number flips bit j depending only on bits
  // above j, so each aligned block of 2^k indices maps onto an aligned block:
  // the first 2^k samples of a pixel stay a scrambled (0,2)-net.
  const std::uint32_t index = owenScramble(m_index, shuffleSeed);
  // owenScramble(reverseBits32(index)) and owenScramble(sobolDim1(index)) with the
  // reversals that cancel left out.
  const std::uint32_t sx = reverseBits32(reversedScramble(index, seedX));
  const std::uint32_t sy = reverseBits32(reversedScramble(sobolDim1Reversed(index), seedY));
  return {toUnitFloat(sx), toUnitFloat(sy)};
}

float PixelSampler::next1D() {
  const std::uint64_t h = mix64(m_pixelKey ^ (0xd1b54a32d192ed03ULL * (m_dimension + 1)));
  m_dimension += 1;
  const auto shuffleSeed = static_cast<std::uint32_t>(h);
  const auto seedX = static_cast<std::uint32_t>(h >> 32);
  const std::uint32_t index = owenScramble(m_index, shuffleSeed);
  return toUnitFloat(reverseBits32(reversedScramble(index, seedX)));
}

}  // namespace ct
