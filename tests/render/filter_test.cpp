#include "render/filter.h"
#include "render/film.h"
#include "render/sampler.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace ct {
namespace {

TEST(Filter, BlackmanHarrisIsOneAtCentreAndNearZeroAtRadius) {
  const PixelFilter2D f(PixelFilter::BlackmanHarris, 1.5);
  // a0 + a1 + a2 + a3 = 1 and a0 - a1 + a2 - a3 = 6e-5.
  EXPECT_NEAR(f.evaluate1D(0.0f), 1.0f, 1e-6f);
  EXPECT_NEAR(f.evaluate1D(1.5f), 6e-5f, 1e-5f);
  EXPECT_EQ(f.evaluate1D(1.6f), 0.0f);
}

TEST(Filter, BoxSamplesItsSquareWithUnitWeight) {
  const PixelFilter2D f(PixelFilter::Box, 0.5);
  float w = 0.0f;
  const glm::vec2 o = f.sample({0.25f, 0.9f}, w);
  EXPECT_FLOAT_EQ(w, 1.0f);
  EXPECT_FLOAT_EQ(o.x, -0.25f);  // the pixel itself: u - 1/2
  EXPECT_FLOAT_EQ(o.y, 0.4f);
  const PixelFilter2D wide(PixelFilter::Box, 1.5);
  EXPECT_FLOAT_EQ(wide.sample({0.0f, 1.0f}, w).x, -1.5f);
  EXPECT_FLOAT_EQ(wide.sample({0.0f, 1.0f}, w).y, 1.5f);
}

TEST(Filter, ImportanceSamplingReproducesFilteredMoments) {
  // E[w g] / E[w] over filter samples must equal int f g / int f, computed here by
  // quadrature of the separable filter for g(x, y) = x^2 and g = cos(2x) (1 + y).
  for (PixelFilter type : {PixelFilter::Gaussian, PixelFilter::BlackmanHarris}) {
    const PixelFilter2D f(type, 1.5);
    double num1 = 0.0, num2 = 0.0, den = 0.0;
    const int n = 4000;
    for (int i = 0; i < n; ++i) {
      const double x = -1.5 + 3.0 * (i + 0.5) / n;
      const double fx = f.evaluate1D(static_cast<float>(x));
      num1 += fx * x * x;
      num2 += fx * std::cos(2.0 * x);
      den += fx;
    }
    const double expectX2 = num1 / den;           // y integrates out
    const double expectCos = num2 / den * 1.0;    // E[1 + y] = 1 by symmetry
    double sw = 0.0, s1 = 0.0, s2 = 0.0;
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int i = 0; i < 200000; ++i) {
      float w = 0.0f;
      const glm::vec2 o = f.sample({u(rng), u(rng)}, w);
      ASSERT_LE(std::abs(o.x), 1.5f);
      ASSERT_EQ(w, 1.0f);  // exact importance sampling of the tabulated filter
      sw += w;
      s1 += w * o.x * o.x;
      s2 += w * std::cos(2.0 * o.x) * (1.0 + o.y);
    }
    EXPECT_NEAR(s1 / sw, expectX2, 0.01 * expectX2);  // the exact filter's moments
    EXPECT_NEAR(s2 / sw, expectCos, 0.01);
  }
}

TEST(Filter, SamplesInvertTheFiltersCumulativeIntegral) {
  // The offset drawn from level u must be where the filter's own cumulative integral,
  // computed here independently (Simpson's rule over the exact 1D filter), reaches u:
  // to quadrature accuracy at the table's levels, and within half of one level's mass
  // (1/2048) between them, where the table interpolates (the most is reached in the
  // tails, where the filter's density changes most across a level: 1.3e-4 for the
  // Gaussian, 2.0e-4 for Blackman-Harris). A level read one entry off would be a whole
  // level (4.9e-4) away, and so would an offset taken without the interpolation.
  for (PixelFilter type : {PixelFilter::Gaussian, PixelFilter::BlackmanHarris}) {
    for (double radius : {0.7, 1.5, 2.5}) {
      const PixelFilter2D f(type, radius);
      const int steps = 200000;  // even, for Simpson
      const double h = 2.0 * radius / steps;
      std::vector<double> cdf(steps + 1, 0.0);  // at x_k = -radius + k h, by pairs of steps
      const auto fx = [&](double x) { return static_cast<double>(f.evaluate1D(static_cast<float>(x))); };
      for (int k = 0; k + 2 <= steps; k += 2) {
        const double a = -radius + k * h;
        const double fa = fx(a), fm = fx(a + h), fb = fx(a + 2 * h);
        cdf[k + 1] = cdf[k] + h / 12.0 * (5 * fa + 8 * fm - fb);  // the first half of the pair
        cdf[k + 2] = cdf[k] + h / 3.0 * (fa + 4 * fm + fb);
      }
      const double total = cdf[steps];
      const auto cumulative = [&](double x) {
        const double pos = std::clamp((x + radius) / h, 0.0, static_cast<double>(steps));
        const int k = std::min(static_cast<int>(pos), steps - 1);
        return (cdf[k] + (pos - k) * (cdf[k + 1] - cdf[k])) / total;
      };
      double worstAtLevels = 0.0, worstBetween = 0.0;
      float previous = -static_cast<float>(radius);
      for (int j = 0; j <= 2048; ++j) {
        float w = 0.0f;
        const float x = f.sample({static_cast<float>(j) / 2048.0f, 0.5f}, w).x;
        worstAtLevels = std::max(worstAtLevels, std::abs(cumulative(x) - j / 2048.0));
        EXPECT_GE(x, previous);  // the inverse of a cumulative integral does not fall
        previous = x;
      }
      std::mt19937 rng(5);
      std::uniform_real_distribution<float> uni(0.0f, 1.0f);
      for (int k = 0; k < 20000; ++k) {
        const float u = uni(rng);
        float w = 0.0f;
        const glm::vec2 o = f.sample({u, 1.0f - u}, w);
        worstBetween = std::max({worstBetween, std::abs(cumulative(o.x) - u), std::abs(cumulative(o.y) - (1.0 - u))});
      }
      EXPECT_LT(worstAtLevels, 2e-5) << "filter " << static_cast<int>(type) << " radius " << radius;
      EXPECT_LT(worstBetween, 0.5 / 2048.0) << "filter " << static_cast<int>(type) << " radius " << radius;
      float w = 0.0f;
      EXPECT_EQ(f.sample({0.0f, 1.0f}, w), glm::vec2(-radius, radius));
    }
  }
}

TEST(Film, AccumulatorMatchesTwoPassStatistics) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 2.0f), uw(0.5f, 1.5f);
  std::vector<float> L, W;
  PixelAccumulator acc;
  for (int i = 0; i < 50; ++i) {
    SampleResult s;
    s.radiance = glm::vec3(u(rng), 1.0f, 0.0f);
    s.alpha = i % 2 == 0 ? 1.0f : 0.0f;
    L.push_back(s.radiance.x);
    W.push_back(uw(rng));
    acc.add(s, W.back());
  }
  // Two-pass reference: weighted mean, then n/(n-1) sum w^2 (L - mu)^2 / (sum w)^2.
  double sw = 0.0, swl = 0.0, swa = 0.0;
  for (std::size_t i = 0; i < L.size(); ++i) {
    sw += W[i];
    swl += W[i] * L[i];
    swa += W[i] * (i % 2 == 0 ? 1.0 : 0.0);
  }
  const double mu = swl / sw;
  double ss = 0.0;
  for (std::size_t i = 0; i < L.size(); ++i) ss += W[i] * W[i] * (L[i] - mu) * (L[i] - mu);
  const double var = ss / (sw * sw) * 50.0 / 49.0;
  PixelValue p;
  acc.resolve(p);
  EXPECT_NEAR(p.color.x, mu, 1e-6);
  EXPECT_FLOAT_EQ(p.color.y, 1.0f);
  EXPECT_NEAR(p.variance.x, var, 1e-7);
  EXPECT_NEAR(p.variance.y, 0.0, 1e-9);  // constant channel
  EXPECT_NEAR(p.alpha, swa / sw, 1e-6);
}

}  // namespace
}  // namespace ct
