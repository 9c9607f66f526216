// Noise-aware diff: independent renders of the same mean pass at the stated rate,
// a 2% bias fails, certain differences are caught, Welch's t keeps the rate with
// estimated variances.
#include "image/diff.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

/// A synthetic "render": per pixel the mean of n samples of mean*(1 + bias) with unit
/// relative noise, and the variance of that mean (exact, or estimated from the samples).
ct::Image fakeRender(int w, int h, int n, float bias, unsigned seed, bool estimateVariance) {
  ct::Image img;
  img.width = w;
  img.height = h;
  img.channels = {"R", "G", "B", "variance.R", "variance.G", "variance.B"};
  img.pixels.resize(static_cast<std::size_t>(w) * h * 6);
  std::mt19937 rng(seed);
  const float sigma = 0.3f;  // per-sample standard deviation
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c) {
        const float mean =
            (0.2f + 0.6f * static_cast<float>(x) / w) * (1.0f + bias) * (c == 1 ? 0.8f : 1.0f);
        std::normal_distribution<float> sample(mean, sigma);
        double s = 0.0, s2 = 0.0;
        for (int k = 0; k < n; ++k) {
          const double v = sample(rng);
          s += v;
          s2 += v * v;
        }
        const double mu = s / n;
        const double sampleVar = (s2 - n * mu * mu) / (n - 1);
        img.at(x, y, c) = static_cast<float>(mu);
        img.at(x, y, 3 + c) =
            static_cast<float>(estimateVariance ? sampleVar / n : sigma * sigma / n);
      }
    }
  }
  return img;
}

ct::DiffOptions noiseOptions(double alpha) {
  ct::DiffOptions o;
  o.flip = ct::FlipMode::Off;
  o.noiseAlpha = alpha;
  o.allowNegative = true;  // a few low pixels can dip below zero with this much noise
  return o;
}

}  // namespace

TEST(NoiseAware, DifferentSeedsPassAndAutoMetricIsNoise) {
  for (unsigned seed = 0; seed < 10; ++seed) {
    const ct::Image a = fakeRender(48, 48, 64, 0.0f, 2 * seed + 1, false);
    const ct::Image b = fakeRender(48, 48, 64, 0.0f, 2 * seed + 2, false);
    const ct::DiffResult r = ct::diffImages(a, b, noiseOptions(1e-3));
    EXPECT_TRUE(r.noise.active);
    EXPECT_EQ(r.metricUsed, ct::DiffMetric::Noise);
    EXPECT_EQ(r.noise.tests, 48 * 48 * 3);
    EXPECT_FALSE(r.noise.rejected) << "seed " << seed << " p=" << r.noise.combinedPValue;
    EXPECT_NE(r.verdict, ct::Verdict::Fail);
    // Without the noise test the same pair fails the default pixel thresholds.
    ct::DiffOptions pixels = noiseOptions(1e-3);
    pixels.metric = ct::DiffMetric::Pixels;
    EXPECT_EQ(ct::diffImages(a, b, pixels).verdict, ct::Verdict::Fail);
  }
}

TEST(NoiseAware, TwoPercentBiasFails) {
  for (unsigned seed = 0; seed < 5; ++seed) {
    const ct::Image a = fakeRender(48, 48, 64, 0.0f, 100 + seed, false);
    const ct::Image b = fakeRender(48, 48, 64, 0.02f, 200 + seed, false);
    const ct::DiffResult r = ct::diffImages(a, b, noiseOptions(1e-3));
    EXPECT_TRUE(r.noise.rejected) << "seed " << seed << " p=" << r.noise.combinedPValue;
    EXPECT_LT(r.noise.meanZ, 0.0);  // B is brighter: a - b < 0
    EXPECT_EQ(r.verdict, ct::Verdict::Fail);
  }
}

TEST(NoiseAware, FalsePositiveRateIsAtMostAlpha) {
  // 200 null comparisons at alpha = 0.05: rejections ~ Binomial(200, <= 0.05); more than
  // 20 would happen with probability < 0.2% if the rate were right.
  int rejected = 0;
  for (unsigned t = 0; t < 200; ++t) {
    const ct::Image a = fakeRender(12, 12, 16, 0.0f, 1000 + 2 * t, false);
    const ct::Image b = fakeRender(12, 12, 16, 0.0f, 1001 + 2 * t, false);
    rejected += ct::diffImages(a, b, noiseOptions(0.05)).noise.rejected;
  }
  EXPECT_LE(rejected, 20);
}

TEST(NoiseAware, WelchTestKeepsRateWithEstimatedVariances) {
  // Variances estimated from 6 samples: the normal test's extreme-value p-values are far
  // too small (heavy tails); Welch's t with the sample counts keeps the stated rate.
  int rejectedT = 0, rejectedNormal = 0;
  for (unsigned t = 0; t < 60; ++t) {
    const ct::Image a = fakeRender(16, 16, 6, 0.0f, 5000 + 2 * t, true);
    const ct::Image b = fakeRender(16, 16, 6, 0.0f, 5001 + 2 * t, true);
    ct::DiffOptions o = noiseOptions(0.05);
    rejectedNormal += ct::diffImages(a, b, o).noise.rejected;
    o.noiseSamplesA = o.noiseSamplesB = 6;
    rejectedT += ct::diffImages(a, b, o).noise.rejected;
  }
  EXPECT_LE(rejectedT, 9);  // expected <= 3 of 60
  EXPECT_GT(rejectedNormal, rejectedT);
  // And the t test still sees a 10% bias at 6 samples.
  const ct::Image a = fakeRender(32, 32, 6, 0.0f, 77, true);
  const ct::Image b = fakeRender(32, 32, 6, 0.1f, 78, true);
  ct::DiffOptions o = noiseOptions(1e-3);
  o.noiseSamplesA = o.noiseSamplesB = 6;
  EXPECT_TRUE(ct::diffImages(a, b, o).noise.rejected);
}

TEST(NoiseAware, DifferenceWithoutVarianceIsCertain) {
  ct::Image a = fakeRender(8, 8, 16, 0.0f, 1, false);
  for (int c = 3; c < 6; ++c) a.at(0, 0, c) = 0.0f;
  ct::Image b = a;
  const ct::DiffResult same = ct::diffImages(a, b, noiseOptions(1e-3));
  EXPECT_FALSE(same.noise.rejected);
  b.at(0, 0, 0) += 1e-4f;  // tiny change where neither image has noise
  for (int c = 3; c < 6; ++c) b.at(0, 0, c) = 0.0f;
  const ct::DiffResult r = ct::diffImages(a, b, noiseOptions(1e-3));
  EXPECT_EQ(r.noise.certainRejections, 1);
  EXPECT_TRUE(r.noise.rejected);
  EXPECT_EQ(r.noise.maxX, 0);
  EXPECT_EQ(r.noise.maxChannel, "R");
}

TEST(NoiseAware, HalfFloatRoundingIsNotADifference) {
  // A noise-free sky stored as half: variances flushed to 0, values one half-ulp apart.
  ct::Image a;
  a.width = 16;
  a.height = 4;
  a.channels = {"R", "G", "B", "variance.R", "variance.G", "variance.B"};
  a.pixels.assign(16 * 4 * 6, 0.0f);
  for (int x = 0; x < 16; ++x)
    for (int y = 0; y < 4; ++y)
      for (int c = 0; c < 3; ++c) a.at(x, y, c) = 0.7890625f;  // exactly a half
  ct::Image b = a;
  for (int x = 0; x < 16; x += 3) b.at(x, 1, 2) = 0.789550781f;  // the next half up
  const ct::DiffResult r = ct::diffImages(a, b, noiseOptions(1e-3));
  EXPECT_TRUE(r.noise.halfQuantization);
  EXPECT_EQ(r.noise.certainRejections, 0);
  EXPECT_FALSE(r.noise.rejected);
  // The same difference between values that are not halves (float data) is certain.
  ct::Image fa = a, fb = b;
  for (float* v : {&fa.at(0, 0, 0), &fb.at(0, 0, 0)}) *v = 0.1f;  // not half-exact
  const ct::DiffResult f = ct::diffImages(fa, fb, noiseOptions(1e-3));
  EXPECT_FALSE(f.noise.halfQuantization);
  EXPECT_GT(f.noise.certainRejections, 0);
  EXPECT_TRUE(f.noise.rejected);
}
