// FLIP: closed-form values on constant images (typed-in CIELAB values of the sRGB
// primaries), edge behaviour, ranges, HDR exposure bracket and pooling.
#include "image/flip.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace {

std::vector<float> constant(int w, int h, float r, float g, float b) {
  std::vector<float> v(static_cast<std::size_t>(w) * h * 3);
  for (std::size_t i = 0; i < v.size(); i += 3) {
    v[i] = r;
    v[i + 1] = g;
    v[i + 2] = b;
  }
  return v;
}

double meanOf(const std::vector<float>& m) {
  double s = 0.0;
  for (float v : m) s += v;
  return s / static_cast<double>(m.size());
}

/// The paper's colour pipeline for two flat colours given in CIELAB, independently of
/// the implementation: Hunt, HyAB, exponent 0.7, remap with pc = 0.4, pt = 0.95.
double flatColorFlip(const double lab1[3], const double lab2[3]) {
  auto hunt = [](const double* l, double* o) {
    o[0] = l[0];
    o[1] = 0.01 * l[0] * l[1];
    o[2] = 0.01 * l[0] * l[2];
  };
  auto hyab = [](const double* p, const double* q) {
    return std::abs(p[0] - q[0]) + std::hypot(p[1] - q[1], p[2] - q[2]);
  };
  // CIELAB (D65) of linear sRGB green and blue primaries.
  const double green[3] = {87.7347, -86.1827, 83.1793};
  const double blue[3] = {32.2970, 79.1875, -107.8602};
  double hg[3], hb[3], h1[3], h2[3];
  hunt(green, hg);
  hunt(blue, hb);
  hunt(lab1, h1);
  hunt(lab2, h2);
  const double cmax = std::pow(hyab(hg, hb), 0.7);
  const double e = std::pow(hyab(h1, h2), 0.7);
  const double knee = 0.4 * cmax;
  return e < knee ? 0.95 * e / knee : 0.95 + (e - knee) / (cmax - knee) * 0.05;
}

}  // namespace

TEST(Flip, IdenticalImagesGiveZero) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> img(40 * 30 * 3);
  for (float& v : img) v = u(rng);
  const std::vector<float> m = ct::ldrFlip(img, img, 40, 30);
  EXPECT_EQ(*std::max_element(m.begin(), m.end()), 0.0f);
  const ct::HdrFlipResult h = ct::hdrFlip(img, img, 40, 30);
  EXPECT_EQ(*std::max_element(h.map.begin(), h.map.end()), 0.0f);
}

TEST(Flip, FlatBlackVersusWhiteMatchesClosedForm) {
  const std::vector<float> black = constant(24, 20, 0, 0, 0), white = constant(24, 20, 1, 1, 1);
  const std::vector<float> m = ct::ldrFlip(black, white, 24, 20);
  const double lab0[3] = {0, 0, 0}, lab100[3] = {100, 0, 0};
  const double expected = flatColorFlip(lab0, lab100);
  EXPECT_NEAR(expected, 0.9674, 5e-4);  // hand calculation of the same formula
  for (float v : m) EXPECT_NEAR(v, expected, 2e-3);
}

TEST(Flip, GreenVersusBlueIsTheMaximumOne) {
  const std::vector<float> g = constant(16, 16, 0, 1, 0), b = constant(16, 16, 0, 0, 1);
  for (float v : ct::ldrFlip(g, b, 16, 16)) EXPECT_NEAR(v, 1.0f, 1e-4f);
}

TEST(Flip, FlatGreyStepMatchesClosedForm) {
  // sRGB 0.5 -> linear 0.21404, L* = 116 * cbrt(0.21404) - 16 = 53.389; sRGB 0.8 ->
  // linear 0.60383, L* = 82.046 (grey: a* = b* = 0).
  const std::vector<float> a = constant(16, 16, 0.5f, 0.5f, 0.5f),
                           b = constant(16, 16, 0.8f, 0.8f, 0.8f);
  const double l1[3] = {53.389, 0, 0}, l2[3] = {82.046, 0, 0};
  const double expected = flatColorFlip(l1, l2);
  for (float v : ct::ldrFlip(a, b, 16, 16)) EXPECT_NEAR(v, expected, 2e-3);
}

TEST(Flip, LargerColourChangeGivesLargerError) {
  const std::vector<float> ref = constant(20, 20, 0.5f, 0.5f, 0.5f);
  double prev = 0.0;
  for (float t : {0.52f, 0.56f, 0.65f, 0.8f, 1.0f}) {
    const double e = meanOf(ct::ldrFlip(ref, constant(20, 20, t, 0.5f, 0.5f), 20, 20));
    EXPECT_GT(e, prev) << t;
    prev = e;
  }
}

TEST(Flip, ValuesStayInUnitInterval) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-0.2f, 1.3f);
  std::vector<float> a(32 * 24 * 3), b(32 * 24 * 3);
  for (float& v : a) v = u(rng);
  for (float& v : b) v = u(rng);
  for (float v : ct::ldrFlip(a, b, 32, 24)) {
    EXPECT_GE(v, 0.0f);
    EXPECT_LE(v, 1.0f);
  }
  std::uniform_real_distribution<float> hdr(0.0f, 50.0f);
  for (float& v : a) v = hdr(rng);
  for (float& v : b) v = hdr(rng);
  for (float v : ct::hdrFlip(a, b, 32, 24).map) {
    EXPECT_GE(v, 0.0f);
    EXPECT_LE(v, 1.0f);
  }
}

TEST(Flip, ShiftedEdgeIsLocal) {
  // A vertical black/white edge moved by one pixel: error concentrates at the edge, the
  // flat areas far from it (beyond the filter radius) stay at zero.
  const int w = 64, h = 8;
  auto edgeAt = [&](int e) {
    std::vector<float> v(static_cast<std::size_t>(w) * h * 3, 0.0f);
    for (int y = 0; y < h; ++y)
      for (int x = e; x < w; ++x)
        for (int c = 0; c < 3; ++c) v[(static_cast<std::size_t>(y) * w + x) * 3 + c] = 1.0f;
    return v;
  };
  const std::vector<float> m = ct::ldrFlip(edgeAt(32), edgeAt(33), w, h);
  EXPECT_GT(m[4 * w + 32], 0.5f);
  EXPECT_EQ(m[4 * w + 2], 0.0f);
  EXPECT_EQ(m[4 * w + 61], 0.0f);
}

TEST(Flip, HdrExposureBracketFollowsToneMapper) {
  // Reference with a bright and a dim half: the start exposure must bring the brightest
  // luminance to ACES(0.6 x) = 0.85 and the stop exposure the median.
  const int w = 16, h = 16;
  std::vector<float> ref(w * h * 3);
  for (int i = 0; i < w * h; ++i)
    for (int c = 0; c < 3; ++c) ref[3 * i + c] = i < w * h / 2 ? 8.0f : 0.25f;
  std::vector<float> test = ref;
  for (float& v : test) v *= 1.5f;
  const ct::HdrFlipResult r = ct::hdrFlip(ref, test, w, h);
  auto aces = [](double x) {
    x *= 0.6;  // Narkowicz's fit expects the 0.6 pre-exposure
    return (x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14);
  };
  EXPECT_NEAR(aces(std::exp2(r.startExposure) * 8.0), 0.85, 1e-6);
  // Median of 128 values 8 and 128 values 0.25 (linear interpolation) is 4.125.
  EXPECT_NEAR(aces(std::exp2(r.stopExposure) * 4.125), 0.85, 1e-6);
  EXPECT_EQ(r.exposures,
            std::max(2, static_cast<int>(std::ceil(r.stopExposure - r.startExposure))));
  EXPECT_GT(meanOf(r.map), 0.01);
}

TEST(Flip, HdrExposureBracketOfMoreThan32StopsIsSpreadOver32Exposures) {
  // One pixel at 3e38 among 1e-38: the bracket spans about 254 stops. The fuzzer's file of
  // such a range took 275 LDR-FLIPs before the bound.
  const int w = 9, h = 9;
  std::vector<float> ref(w * h * 3, 1e-38f);
  for (int c = 0; c < 3; ++c) ref[c] = 3e38f;
  std::vector<float> test = ref;
  test[3 * 40] *= 4.0f;  // a dim pixel made brighter: seen only at the long exposures
  const ct::HdrFlipResult r = ct::hdrFlip(ref, test, w, h);
  EXPECT_GT(r.stopExposure - r.startExposure, 250.0);
  EXPECT_EQ(r.exposures, ct::kMaxHdrFlipExposures);
  // The bracket is still covered to its stop: the change in the dim pixel is found.
  EXPECT_GT(r.map[40], 0.05f);
  EXPECT_LT(r.map[0], 0.01f);
  // At the long exposures the bright pixel is 3e38 x 2^147, past float's range: it must
  // tone-map to white, not to inf / inf, so that an image compared with itself is 0.
  const ct::HdrFlipResult self = ct::hdrFlip(ref, ref, w, h);
  EXPECT_EQ(*std::max_element(self.map.begin(), self.map.end()), 0.0f);
  // Just under the bound, one exposure per stop as before.
  std::vector<float> narrow(w * h * 3, 1.0f);
  for (int c = 0; c < 3; ++c) narrow[c] = std::exp2(30.0f);
  const ct::HdrFlipResult n = ct::hdrFlip(narrow, narrow, w, h);
  EXPECT_EQ(n.exposures, static_cast<int>(std::ceil(n.stopExposure - n.startExposure)));
  EXPECT_LT(n.exposures, ct::kMaxHdrFlipExposures);
  EXPECT_GE(n.exposures, 29);
}

TEST(Flip, HdrErrorGrowsWithBrightnessChange) {
  const int w = 16, h = 16;
  std::vector<float> ref = constant(w, h, 2.0f, 1.0f, 0.5f);
  auto scaled = [&](float s) {
    std::vector<float> t = ref;
    for (float& v : t) v *= s;
    return t;
  };
  const double small = meanOf(ct::hdrFlip(ref, scaled(1.05f), w, h).map);
  const double large = meanOf(ct::hdrFlip(ref, scaled(2.0f), w, h).map);
  EXPECT_GT(small, 0.0);
  EXPECT_GT(large, small);
}

TEST(Flip, PoolingMeanWeightedMedianMax) {
  const std::vector<float> m{0.1f, 0.2f, 0.3f, 0.4f};
  const ct::FlipPool p = ct::poolFlip(m, {});
  EXPECT_NEAR(p.mean, 0.25, 1e-7);
  EXPECT_NEAR(p.max, 0.4, 1e-7);
  EXPECT_EQ(p.maxIndex, 3);
  // Cumulative error 0.1, 0.3, 0.6 of 1.0: half the mass is reached at 0.3.
  EXPECT_NEAR(p.weightedMedian, 0.3, 1e-7);
  // Mostly zeros: the ordinary median would be 0, the weighted one is the error level.
  const ct::FlipPool q = ct::poolFlip({0, 0, 0, 0, 0, 0.8f}, {});
  EXPECT_NEAR(q.weightedMedian, 0.8, 1e-7);
  // Include mask drops the 0.4.
  const ct::FlipPool r = ct::poolFlip(m, {1, 1, 1, 0});
  EXPECT_NEAR(r.mean, 0.2, 1e-7);
  EXPECT_NEAR(r.max, 0.3, 1e-7);
}
