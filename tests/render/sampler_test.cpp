#include "render/sampler.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <set>
#include <vector>

namespace ct {
namespace {

TEST(Sampler, SameInputsGiveSameNumbers) {
  for (int s = 0; s < 8; ++s) {
    PixelSampler a(42, 3, 7, s), b(42, 3, 7, s);
    for (int d = 0; d < 20; ++d) {
      const glm::vec2 va = a.next2D(), vb = b.next2D();
      EXPECT_EQ(va.x, vb.x);
      EXPECT_EQ(va.y, vb.y);
      EXPECT_EQ(a.next1D(), b.next1D());
    }
  }
}

TEST(Sampler, DifferentPixelsSeedsAndSamplesDiffer) {
  const float base = PixelSampler(1, 10, 10, 0).next2D().x;
  EXPECT_NE(base, PixelSampler(1, 11, 10, 0).next2D().x);
  EXPECT_NE(base, PixelSampler(1, 10, 11, 0).next2D().x);
  EXPECT_NE(base, PixelSampler(2, 10, 10, 0).next2D().x);
  EXPECT_NE(base, PixelSampler(1, 10, 10, 1).next2D().x);
}

TEST(Sampler, SobolSecondDimensionMatchesTable) {
  // The second Sobol dimension in natural (not Gray-code) order, from its direction numbers
  // v1 = 0.1b, v2 = 0.11b, v3 = 0.101b worked by hand: index 5 = v1 ^ v3 = 0.001b = 1/8, etc.
  const std::array<double, 8> expected{0.0, 0.5, 0.75, 0.25, 0.625, 0.125, 0.375, 0.875};
  for (std::uint32_t i = 0; i < 8; ++i) {
    EXPECT_DOUBLE_EQ(sobolDim1(i) * 0x1.0p-32, expected[i]) << i;
  }
}

TEST(Sampler, SobolSecondDimensionIsPascalMatrixModTwo) {
  // Independent construction: output bit j (from the top) = XOR_i index_bit_i * C(i, j) mod 2,
  // with C(i, j) odd iff (j & i) == j (Lucas' theorem).
  for (std::uint32_t index = 0; index < 4096; ++index) {
    std::uint32_t expected = 0;
    for (int j = 0; j < 32; ++j) {
      int bit = 0;
      for (int i = 0; i < 32; ++i) {
        if (((index >> i) & 1u) && ((static_cast<std::uint32_t>(j) & static_cast<std::uint32_t>(i)) ==
                                    static_cast<std::uint32_t>(j))) {
          bit ^= 1;
        }
      }
      if (bit) expected |= 1u << (31 - j);
    }
    ASSERT_EQ(sobolDim1(index), expected) << index;
  }
}

TEST(Sampler, OwenScrambleIsABijectionThatKeepsPrefixBlocks) {
  // On 8-bit values placed in the top byte: a permutation, and values sharing their top k
  // bits stay together (the defining property of a nested scramble).
  for (std::uint32_t seed : {0u, 1u, 0xdeadbeefu}) {
    std::set<std::uint32_t> images;
    for (std::uint32_t v = 0; v < 256; ++v) images.insert(owenScramble(v << 24, seed) >> 24);
    EXPECT_EQ(images.size(), 256u);
    for (std::uint32_t v = 0; v < 256; v += 2) {
      EXPECT_EQ(owenScramble(v << 24, seed) >> 25, owenScramble((v + 1) << 24, seed) >> 25);
    }
  }
}

TEST(Sampler, First16SamplesOfAPairFormA02Net) {
  // Each elementary interval of area 1/16 holds exactly one of the first 16 points.
  for (int pixel = 0; pixel < 20; ++pixel) {
    std::vector<glm::vec2> pts;
    for (int s = 0; s < 16; ++s) {
      PixelSampler sampler(7, pixel, 3 * pixel, s);
      sampler.next2D();  // use the second pair, so the check is not only about dimension 0
      pts.push_back(sampler.next2D());
    }
    for (int kx = 0; kx <= 4; ++kx) {
      const int nx = 1 << kx, ny = 1 << (4 - kx);
      std::vector<int> count(16, 0);
      for (const auto& p : pts) {
        const int cx = static_cast<int>(p.x * nx), cy = static_cast<int>(p.y * ny);
        ++count[cy * nx + cx];
      }
      for (int c : count) EXPECT_EQ(c, 1) << "pixel " << pixel << " shape " << nx << "x" << ny;
    }
  }
}

TEST(Sampler, ValuesAreUniformAndDimensionsUncorrelated) {
  double sum = 0.0, sumXY = 0.0;
  int n = 0;
  for (int y = 0; y < 32; ++y) {
    for (int x = 0; x < 32; ++x) {
      for (int s = 0; s < 4; ++s) {
        PixelSampler sampler(3, x, y, s);
        const float a = sampler.next1D();
        const float b = sampler.next1D();
        ASSERT_GE(a, 0.0f);
        ASSERT_LT(a, 1.0f);
        sum += a;
        sumXY += (a - 0.5) * (b - 0.5);
        ++n;
      }
    }
  }
  EXPECT_NEAR(sum / n, 0.5, 0.01);
  EXPECT_NEAR(sumXY / n, 0.0, 0.005);  // var(u) = 1/12, so 0.005 is ~6% correlation
}

}  // namespace
}  // namespace ct
