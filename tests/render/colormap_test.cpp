#include "render/colormap.h"
#include "render/curve_ranges.h"
#include "render/output.h"

#include "curves/analysis.h"
#include "curves/piecewise_bezier_curve.h"
#include "curves/presets.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

namespace ct {
namespace {

float luminance(const glm::vec3& c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

TEST(Colormap, ViridisEndpointsAndMonotoneLightness) {
  // viridis(0) = #440154, viridis(1) = #fde725 (display values), returned linear.
  EXPECT_NEAR(linearToSrgb(viridis(0.0f).x), 0.267f, 1e-3f);
  EXPECT_NEAR(linearToSrgb(viridis(0.0f).z), 0.329f, 1e-3f);
  EXPECT_NEAR(linearToSrgb(viridis(1.0f).x), 0.993f, 1e-3f);
  EXPECT_NEAR(linearToSrgb(viridis(1.0f).y), 0.906f, 1e-3f);
  float prev = -1.0f;
  for (int i = 0; i <= 100; ++i) {
    const float l = luminance(viridis(static_cast<float>(i) / 100.0f));
    EXPECT_GT(l, prev) << i;  // the map's defining property: lightness grows monotonically
    prev = l;
  }
}

TEST(Colormap, SrgbTransferRoundTrips) {
  for (float c : {0.0f, 0.002f, 0.04f, 0.2f, 0.5f, 1.0f}) EXPECT_NEAR(srgbToLinear(linearToSrgb(c)), c, 1e-6f);
  EXPECT_NEAR(linearToSrgb(0.18f), 0.4613f, 1e-3f);  // 18% grey is ~118/255 in sRGB
}

TEST(Colormap, IdColoursAreDistinct) {
  std::set<std::tuple<int, int, int>> seen;
  for (std::uint32_t id = 0; id < 64; ++id) {
    const glm::vec3 c = idColor(id);
    seen.insert({static_cast<int>(c.x * 50), static_cast<int>(c.y * 50), static_cast<int>(c.z * 50)});
    EXPECT_EQ(c, idColor(id));
  }
  EXPECT_GT(seen.size(), 55u);
}

TEST(CurveRanges, CircleHasConstantSpeedAndCurvature) {
  const auto circle = makeCircle({0.0, 0.0, 0.0}, 2.0);
  const CurveRanges r = computeCurveRanges(*circle);
  EXPECT_NEAR(r.speedMin, 2.0 * M_PI * 2.0, 1e-9);  // one turn per unit t
  EXPECT_NEAR(r.speedMax, 2.0 * M_PI * 2.0, 1e-9);
  EXPECT_NEAR(r.curvatureMin, 0.5, 1e-9);
  EXPECT_NEAR(r.curvatureMax, 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(normalizeInRange(0.5, r.curvatureMin, r.curvatureMax), 0.5);
}

TEST(CurveRanges, IncludeBothSidesOfAJoint) {
  // Two cubic pieces glued C1 but not C2 at t = 1/2: the one-sided curvatures at the joint
  // differ and both lie inside the range.
  const auto c = makeBezier({{0, 0, 0}, {1, 1, 0}, {2, 1, 0}, {3, 0, 0}, {4, -1, 0}, {5, 3, 0}, {6, 0, 0}}, 3);
  const CurveRanges r = computeCurveRanges(*c);
  ASSERT_EQ(c->joints().size(), 1u);
  const double tj = c->joints()[0];
  const CurveDerivs left = c->evaluate(tj, Side::Left), right = c->evaluate(tj, Side::Right);
  const auto kappa = [](const CurveDerivs& d) {
    return glm::length(glm::cross(d.d1, d.d2)) / std::pow(glm::length(d.d1), 3.0);
  };
  EXPECT_GT(std::abs(kappa(left) - kappa(right)), 0.05);
  for (double k : {kappa(left), kappa(right), curvature(*c, 0.1), curvature(*c, 0.9)}) {
    EXPECT_GE(k, r.curvatureMin - 1e-12);
    EXPECT_LE(k, r.curvatureMax + 1e-12);
  }
}

TEST(Tonemap, FilmicCurveAndClamp) {
  EXPECT_EQ(tonemapValue(0.0f, Tonemap::Filmic), 0.0f);
  EXPECT_NEAR(tonemapValue(1.0f, Tonemap::Filmic), 2.54f / 3.16f, 1e-6f);  // (2.51 + 0.03) / (2.43 + 0.59 + 0.14)
  EXPECT_EQ(tonemapValue(1e6f, Tonemap::Filmic), 1.0f);
  EXPECT_EQ(tonemapValue(0.3f, Tonemap::None), 0.3f);
  EXPECT_EQ(tonemapValue(3.0f, Tonemap::Clamp), 1.0f);
  float prev = 0.0f;
  for (int i = 1; i < 70; ++i) {  // the curve reaches 1 at x ~ 7.24
    const float v = tonemapValue(static_cast<float>(i) * 0.1f, Tonemap::Filmic);
    EXPECT_GT(v, prev);
    prev = v;
  }
}

}  // namespace
}  // namespace ct

namespace ct {
namespace {

TEST(CurveRanges, CurvatureColourIsLogarithmicAndSpansTheRange) {
  CurveRanges r;
  r.curvatureMin = 0.0;
  r.curvatureMax = 100.0;
  EXPECT_DOUBLE_EQ(curvatureColorParam(0.0, r), 0.0);
  EXPECT_DOUBLE_EQ(curvatureColorParam(100.0, r), 1.0);
  // g = log(k + 1): g(9) - g(0) = log 10 is half of g(100) - g(0) ~ log 101.
  EXPECT_NEAR(curvatureColorParam(9.0, r), std::log(10.0) / std::log(101.0), 1e-12);
  // A jump from 2 to 3 (a C1 joint) moves the colour as much as one from 20 to ~31.
  const double low = curvatureColorParam(3.0, r) - curvatureColorParam(2.0, r);
  EXPECT_GT(low, 0.05);
}

}  // namespace
}  // namespace ct
