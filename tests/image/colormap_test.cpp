// magma colormap: endpoints from matplotlib's table and monotone lightness.
#include "image/colormap.h"

#include <gtest/gtest.h>

#include <cmath>

TEST(Colormap, MagmaEndpointsAndMiddle) {
  const auto lo = ct::magma(0.0f);
  const auto hi = ct::magma(1.0f);
  // matplotlib magma: first entry (0.001462, 0.000466, 0.013866), last (0.987053, 0.991438,
  // 0.749504).
  EXPECT_NEAR(lo[0], 0.001462f, 1e-6f);
  EXPECT_NEAR(lo[1], 0.000466f, 1e-6f);
  EXPECT_NEAR(lo[2], 0.013866f, 1e-6f);
  EXPECT_NEAR(hi[0], 0.987053f, 1e-6f);
  EXPECT_NEAR(hi[1], 0.991438f, 1e-6f);
  EXPECT_NEAR(hi[2], 0.749504f, 1e-6f);
  // Out-of-range and NaN inputs clamp.
  EXPECT_EQ(ct::magma(-3.0f), lo);
  EXPECT_EQ(ct::magma(7.0f), hi);
  EXPECT_EQ(ct::magma(NAN), lo);
}

TEST(Colormap, MagmaLightnessIncreases) {
  // A perceptually uniform sequential map: luminance of the decoded colour rises throughout.
  auto lum = [](float t) {
    const auto c = ct::magma(t);
    auto lin = [](float v) {
      return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
    };
    return 0.2126f * lin(c[0]) + 0.7152f * lin(c[1]) + 0.0722f * lin(c[2]);
  };
  float prev = lum(0.0f);
  for (int i = 1; i <= 512; ++i) {
    const float l = lum(static_cast<float>(i) / 512.0f);
    EXPECT_GE(l, prev) << i;
    prev = l;
  }
  EXPECT_GT(lum(1.0f), 50.0f * lum(0.0f));
}
