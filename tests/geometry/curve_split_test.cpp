// Splitting long segments for tracing (geometry/curve_split.h): the piece count
// rule, exactness of the pieces, and that a split tube is hit exactly where the
// unsplit one is.

#include "geometry/curve_split.h"

#include "geometry/curve_lowering.h"
#include "geometry_test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ct {
namespace {

using test::curveDesc;

/// Bernstein form written out (independent of curve_buffers.cpp's hodograph code).
glm::dvec4 bernstein3(const std::array<glm::dvec4, 4>& b, double u) {
  const double v = 1.0 - u;
  return v * v * v * b[0] + 3.0 * u * v * v * b[1] + 3.0 * u * u * v * b[2] + u * u * u * b[3];
}

TEST(CurveSplit, StraightSegmentPieceCountIsLengthOverRatioTimesRadius) {
  CurveSplit split;
  split.lengthRatio = 10.0;
  split.maxPieces = 64;
  // Straight, evenly spaced: control polygon length = arc length = 3; r = 0.01:
  // ceil(3 / (10 * 0.01)) = 30 pieces; no turning.
  const std::array<glm::dvec4, 4> bz{glm::dvec4(0, 0, 0, 0.01), glm::dvec4(1, 0, 0, 0.01),
                                     glm::dvec4(2, 0, 0, 0.01), glm::dvec4(3, 0, 0, 0.01)};
  EXPECT_EQ(splitPieceCount(bz, split), 30);
  split.maxPieces = 16;
  EXPECT_EQ(splitPieceCount(bz, split), 16);
  split.enabled = false;
  EXPECT_EQ(splitPieceCount(bz, split), 1);
}

TEST(CurveSplit, TurningAloneForcesPieces) {
  CurveSplit split;
  split.lengthRatio = 0.0;  // length ignored
  split.maxTurnDegrees = 30.0;
  // Legs along +x, +y, -x: two right angles = 180 degrees of turning -> 6 pieces.
  const std::array<glm::dvec4, 4> bz{glm::dvec4(0, 0, 0, 0.1), glm::dvec4(1, 0, 0, 0.1), glm::dvec4(1, 1, 0, 0.1),
                                     glm::dvec4(0, 1, 0, 0.1)};
  EXPECT_EQ(splitPieceCount(bz, split), 6);
}

TEST(CurveSplit, PiecesTraceTheSameCurveAndParameters) {
  const CurveDesc d = curveDesc(makeBezier({Vec3(0, 0, 0), Vec3(0.3, 0.9, 0.1), Vec3(0.8, -0.4, 0.2), Vec3(1.2, 0.5, 0)}),
                                0.005);
  const CurveBuffers b = lowerCurve(d, 0);
  ASSERT_EQ(b.segmentCount(), 1u);
  const CurveSplit split;  // defaults: length 1.8+ over 16 * 0.005 -> many pieces
  const CurveBuffers s = splitForTracing(b, split);
  ASSERT_GT(s.segmentCount(), 1u);
  EXPECT_EQ(s.basis, CurveBasis::Bezier);
  EXPECT_EQ(s.style, CurveStyle::Round);
  const std::array<glm::dvec4, 4> whole = segmentBezier(b, 0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  double t = 0.0;
  for (std::size_t k = 0; k < s.segmentCount(); ++k) {
    // Contiguous global parameter ranges covering [0, 1].
    EXPECT_DOUBLE_EQ(s.segmentRange[k].t0, t);
    t = s.segmentRange[k].t1;
    const std::array<glm::dvec4, 4> piece = segmentBezier(s, k);
    for (int i = 0; i < 5; ++i) {
      const double u = uni(rng);
      const glm::dvec4 a = bernstein3(piece, u);
      const glm::dvec4 e = bernstein3(whole, s.segmentRange[k].at(u));  // global t == local u of the one segment
      // Float control points: agreement to float rounding of coordinates ~1.
      EXPECT_NEAR(a.x, e.x, 1e-6);
      EXPECT_NEAR(a.y, e.y, 1e-6);
      EXPECT_NEAR(a.z, e.z, 1e-6);
      EXPECT_NEAR(a.w, e.w, 1e-8);
    }
  }
  EXPECT_DOUBLE_EQ(t, 1.0);
}

TEST(CurveSplit, ShortSegmentsAndLinearCurvesAreLeftAlone) {
  // 0.1 long, radius 0.01: 10 radii < 16 and straight: one piece -> nothing to split.
  const CurveDesc shortOne = curveDesc(makeBezier({Vec3(0, 0, 0), Vec3(0.033, 0, 0), Vec3(0.066, 0, 0), Vec3(0.1, 0, 0)}), 0.01);
  EXPECT_EQ(splitForTracing(lowerCurve(shortOne, 0), CurveSplit{}).segmentCount(), 0u);
  CurveDesc poly = curveDesc(makeBezier({Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(2, 0, 0), Vec3(3, 1, 0)}), 0.001,
                             CurveDesc::Shape::Polyline);
  EXPECT_EQ(splitForTracing(lowerCurve(poly, 0), CurveSplit{}).segmentCount(), 0u);
}

/// Hits of a row of parallel rays across a long bent tube, with and without splitting.
std::vector<int> hitsAcross(bool split, std::vector<double>& params) {
  SceneDesc desc;
  desc.materials.push_back(MaterialDesc{});
  desc.curves.push_back(curveDesc(makeBezier({Vec3(-1, 0, 0), Vec3(-0.3, 0.6, 0), Vec3(0.3, -0.6, 0), Vec3(1, 0, 0)}),
                                  0.01));
  GeometryOptions opt;
  opt.split.enabled = split;
  const auto scene = TraceableScene::build(desc, opt, {});
  EXPECT_EQ(scene->stats().tracedSegments > 1, split);
  std::vector<int> hits;
  for (int i = 0; i < 4000; ++i) {
    Ray r;
    r.origin = Vec3f(-1.1f + 2.2f * static_cast<float>(i) / 4000.0f, 0.0f, 5.0f);
    // Slanted so the rays cross the tube at many heights.
    r.origin.y = -0.3f + 0.6f * static_cast<float>((i * 37) % 4000) / 4000.0f;
    r.direction = Vec3f(0.0f, 0.0f, -1.0f);
    SurfaceHit h;
    const bool hit = scene->intersect(r, h);
    hits.push_back(hit ? 1 : 0);
    params.push_back(hit ? h.curveParam : -1.0);
  }
  return hits;
}

TEST(CurveSplit, SplitTubeIsHitWhereTheWholeOneIs) {
  std::vector<double> tSplit, tWhole;
  const std::vector<int> a = hitsAcross(true, tSplit), b = hitsAcross(false, tWhole);
  int hits = 0, differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    hits += b[i];
    differ += a[i] != b[i];
    // Same surface point -> same curve parameter (both are projected exactly in double).
    if (a[i] && b[i]) {
      EXPECT_NEAR(tSplit[i], tWhole[i], 1e-4);
    }
  }
  ASSERT_GT(hits, 20);
  EXPECT_LE(differ, 1) << "of " << hits << " hits";
}

TEST(CurveSplit, SceneGeometrySettingsReachTheBuild) {
  // The scene's defaults are the splitter's.
  const GeometryOptions defaults = geometryOptionsFor(SceneDesc{}, 0);
  EXPECT_EQ(defaults.split.enabled, CurveSplit{}.enabled);
  EXPECT_EQ(defaults.split.lengthRatio, CurveSplit{}.lengthRatio);
  EXPECT_EQ(defaults.split.maxTurnDegrees, CurveSplit{}.maxTurnDegrees);
  EXPECT_EQ(defaults.split.maxPieces, CurveSplit{}.maxPieces);
  // A straight segment of length 2 and radius 0.013: ceil(2 / (K 0.013)) pieces.
  auto sceneWithRatio = [](bool split, double ratio) {
    std::vector<CurveDesc> curves;
    curves.push_back(curveDesc(test::straightBezier(), 0.013));
    SceneDesc desc = test::sceneWith(std::move(curves));
    desc.geometry.split = split;
    desc.geometry.splitLengthRatio = ratio;
    desc.geometry.splitMaxPieces = 64;
    return desc;
  };
  for (double ratio : {4.0, 7.0, 30.0}) {  // 38.5, 22.0 and 5.1 pieces: no count on an integer boundary
    const SceneDesc desc = sceneWithRatio(true, ratio);
    const auto built = test::build(desc, geometryOptionsFor(desc, 1));
    EXPECT_EQ(built.scene->stats().tracedSegments, static_cast<std::size_t>(std::ceil(2.0 / (ratio * 0.013))))
        << "ratio " << ratio;
  }
  const SceneDesc off = sceneWithRatio(false, 4.0);
  EXPECT_EQ(test::build(off, geometryOptionsFor(off, 1)).scene->stats().tracedSegments, 1u);
}

}  // namespace
}  // namespace ct
