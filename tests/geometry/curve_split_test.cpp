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
  EXPECT_EQ(defaults.split.piecesPerRay, CurveSplit{}.piecesPerRay);
  EXPECT_EQ(defaults.split.refinePiecesPerRay, CurveSplit{}.refinePiecesPerRay);
  // A straight segment of length 2 and radius 0.013: ceil(2 / (K 0.013)) pieces.
  auto sceneWithRatio = [](bool split, double ratio) {
    std::vector<CurveDesc> curves;
    curves.push_back(curveDesc(test::straightBezier(), 0.013));
    SceneDesc desc = test::sceneWith(std::move(curves));
    desc.geometry.split = split;
    desc.geometry.splitLengthRatio = ratio;
    desc.geometry.splitRefinePiecesPerRay = 0.0;  // as a scene file that sets the ratio gets it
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

TEST(CurveSplit, RayBudgetGoesToTheSegmentsThatAskForTheMostPieces) {
  CurveSplit split;
  split.maxPieces = 8;
  split.piecesPerRay = 1.0;
  PieceHistogram h(9, 0);
  h[1] = 100;  // whole anyway: no extra pieces
  h[2] = 10;   // 10 extra pieces
  h[4] = 5;    // 15 extra pieces
  split.expectedRays = 0.0;  // unknown: no limit
  EXPECT_EQ(splitThreshold(h, split), 2);
  split.expectedRays = 25.0;  // both fit exactly
  EXPECT_EQ(splitThreshold(h, split), 2);
  split.expectedRays = 24.0;  // only the segments of 4 pieces
  EXPECT_EQ(splitThreshold(h, split), 4);
  split.expectedRays = 15.0;
  EXPECT_EQ(splitThreshold(h, split), 4);
  split.expectedRays = 14.0;  // not even those
  EXPECT_EQ(splitThreshold(h, split), 9);
  split.piecesPerRay = 0.0;  // no budget
  EXPECT_EQ(splitThreshold(h, split), 2);
}

TEST(CurveSplit, RefinementTakesTheFinestLevelWithinItsBudget) {
  CurveSplit split;
  split.maxPieces = 8;
  split.piecesPerRay = 1.0;
  split.refinePiecesPerRay = 0.5;
  split.lengthRatio = 16.0;
  EXPECT_EQ(emptyPieceHistograms(split).size(), 1u) << "no expected rays: nothing to refine for";
  split.expectedRays = 100.0;
  std::vector<PieceHistogram> levels = emptyPieceHistograms(split);
  ASSERT_EQ(levels.size(), static_cast<std::size_t>(kMaxRefinements) + 1);
  levels[0][1] = 10;  // 10 segments: whole at the rule's ratio,
  levels[0][2] = 10;  // 10 extra pieces
  levels[1][2] = 20;  // 20 at half the ratio
  levels[2][4] = 20;  // 60 at a quarter
  EXPECT_EQ(extraPieces(levels[0]), 10u);
  EXPECT_EQ(extraPieces(levels[2]), 60u);

  // Refinement budget 50: half the ratio fits, a quarter does not.
  SplitChoice c = chooseSplit(levels, split);
  EXPECT_EQ(c.refinements, 1);
  EXPECT_EQ(c.split.lengthRatio, 8.0);
  EXPECT_EQ(c.split.splitFrom, 2);  // a refined split splits every segment its rule asks to
  // 60 fits exactly: a quarter.
  split.expectedRays = 120.0;
  c = chooseSplit(levels, split);
  EXPECT_EQ(c.refinements, 2);
  EXPECT_EQ(c.split.lengthRatio, 4.0);
  // The split's own budget bounds the refinement too (here 0.3 x 120 = 36).
  split.piecesPerRay = 0.3;
  EXPECT_EQ(chooseSplit(levels, split).refinements, 1);
  // Both budgets 0.3 x 39 = 11.7, below the first level's 20: the rule's ratio, and its 10 extra pieces fit.
  split.expectedRays = 39.0;
  c = chooseSplit(levels, split);
  EXPECT_EQ(c.refinements, 0);
  EXPECT_EQ(c.split.lengthRatio, 16.0);
  EXPECT_EQ(c.split.splitFrom, 2);
  split.expectedRays = 30.0;  // budget 9 < 10: not even the rule's pieces fit
  EXPECT_EQ(chooseSplit(levels, split).split.splitFrom, 9);
  // The search stops at the first level over the budget (for real counts the finer ones
  // ask for at least as many pieces).
  split.piecesPerRay = 1.0;
  split.expectedRays = 120.0;
  levels[1][2] = 0;
  levels[1][8] = 10;  // 70 extra at half the ratio, over 0.5 x 120
  EXPECT_EQ(chooseSplit(levels, split).refinements, 0);
  // No refinement budget: the rule's ratio, and only level 0 is counted.
  split.refinePiecesPerRay = 0.0;
  EXPECT_EQ(emptyPieceHistograms(split).size(), 1u);
  EXPECT_EQ(chooseSplit({levels[0]}, split).refinements, 0);
}

/// 3 long straight curves (2 units, 10 pieces each by the rule) and 20 short ones
/// (0.3 units, 2 pieces each), radius 0.013, side by side along y. `refine`: the
/// refinement's budget (0: the rule's ratio always).
SceneDesc longAndShortCurves(int width, int height, int spp, double piecesPerRay, double refine = 0.0) {
  std::vector<CurveDesc> curves;
  for (int i = 0; i < 23; ++i) {
    const double y = -0.55 + 0.05 * i;
    const double half = i < 3 ? 1.0 : 0.15;
    curves.push_back(curveDesc(makeBezier({Vec3(-half, y, 0), Vec3(-half / 3, y, 0), Vec3(half / 3, y, 0), Vec3(half, y, 0)}),
                               0.013));
  }
  SceneDesc desc = test::sceneWith(std::move(curves));
  desc.film.width = width;
  desc.film.height = height;
  desc.film.spp = spp;
  desc.integrator.type = IntegratorDesc::Type::Debug;  // one ray per sample
  desc.geometry.splitPiecesPerRay = piecesPerRay;
  desc.geometry.splitRefinePiecesPerRay = refine;
  return desc;
}

TEST(CurveSplit, ARenderOfFewRaysDrawsTheShortSegmentsWhole) {
  // Extra pieces wanted: 3 x 9 for the long curves, 20 x 1 for the short ones.
  // 4x4 pixels at 1 spp, 2 pieces per ray: a budget of 32 pays for the long curves only.
  const SceneDesc few = longAndShortCurves(4, 4, 1, 2.0);
  EXPECT_EQ(geometryOptionsFor(few, 1).split.expectedRays, 16.0);
  for (int threads : {1, 2}) {
    const auto built = test::build(few, geometryOptionsFor(few, threads));
    const BuildStats& st = built.scene->stats();
    EXPECT_EQ(st.curveSegments, 23u);
    EXPECT_EQ(st.tracedSegments, 3u * 10u + 20u) << threads << " threads";
    EXPECT_EQ(st.unsplitSegments, 20u);
    EXPECT_EQ(st.wantedExtraPieces, 47u);
    EXPECT_EQ(st.split.splitFrom, 10);  // k* = the long curves' count
    EXPECT_EQ(st.split.lengthRatio, 16.0);
  }
  // 64x64 pixels pay for every piece; a budget of 0 is no limit.
  for (const auto& [size, perRay] : {std::pair{64, 2.0}, std::pair{4, 0.0}}) {
    const SceneDesc full = longAndShortCurves(size, size, 1, perRay);
    const auto built = test::build(full, geometryOptionsFor(full, 2));
    EXPECT_EQ(built.scene->stats().tracedSegments, 3u * 10u + 20u * 2u);
    EXPECT_EQ(built.scene->stats().unsplitSegments, 0u);
  }
  // The path tracer counts three rays per sample, AO two.
  SceneDesc path = longAndShortCurves(4, 4, 1, 2.0);
  path.integrator.type = IntegratorDesc::Type::Path;
  EXPECT_EQ(geometryOptionsFor(path, 1).split.expectedRays, 48.0);
  path.integrator.type = IntegratorDesc::Type::Ao;
  EXPECT_EQ(geometryOptionsFor(path, 1).split.expectedRays, 32.0);
}

TEST(CurveSplit, ARenderOfManyRaysGetsFinerPieces) {
  // Pieces per curve by the rule (length L, radius 0.013, at most 16 pieces):
  //   ratio 16: long ceil(2 / 0.208) = 10, short ceil(0.3 / 0.208) = 2  -> 47 extra
  //   ratio  8: long ceil(19.2) -> 16,     short ceil(2.88) = 3         -> 85 extra
  //   ratio  4: long 39 -> 16,             short ceil(5.77) = 6         -> 145 extra
  // One debug ray per pixel, refinement budget 0.05 per ray.
  struct Case {
    int size;
    std::size_t traced;
    int refinements;
  };
  for (const Case& c : {Case{40, 3 * 10 + 20 * 2, 0},    // 80 < 85
                        Case{48, 3 * 16 + 20 * 3, 1},    // 85 <= 115.2 < 145
                        Case{64, 3 * 16 + 20 * 6, 2}}) {  // 145 <= 204.8
    const SceneDesc desc = longAndShortCurves(c.size, c.size, 1, 0.15, 0.05);
    for (int threads : {1, 2}) {
      const auto built = test::build(desc, geometryOptionsFor(desc, threads));
      const BuildStats& st = built.scene->stats();
      EXPECT_EQ(st.tracedSegments, c.traced) << c.size << " pixels, " << threads << " threads";
      EXPECT_EQ(st.splitRefinements, c.refinements) << c.size;
      EXPECT_EQ(st.split.lengthRatio, 16.0 / (1 << c.refinements)) << c.size;
      EXPECT_EQ(st.split.splitFrom, 2);
      EXPECT_EQ(st.unsplitSegments, 0u);
      EXPECT_EQ(st.wantedExtraPieces, 47u);  // what the rule's ratio asks for
    }
  }
  // Unset, the budget is CurveSplit's for the path tracer and 0 for the debug and AO views,
  // whose camera rays did not gain; set, it holds for every integrator.
  SceneDesc unset = longAndShortCurves(64, 64, 1, 0.15);
  unset.geometry.splitRefinePiecesPerRay.reset();
  EXPECT_EQ(geometryOptionsFor(unset, 1).split.refinePiecesPerRay, 0.0);  // debug
  EXPECT_EQ(test::build(unset, geometryOptionsFor(unset, 1)).scene->stats().splitRefinements, 0);
  unset.integrator.type = IntegratorDesc::Type::Ao;
  EXPECT_EQ(geometryOptionsFor(unset, 1).split.refinePiecesPerRay, 0.0);
  unset.integrator.type = IntegratorDesc::Type::Path;
  EXPECT_EQ(geometryOptionsFor(unset, 1).split.refinePiecesPerRay, CurveSplit{}.refinePiecesPerRay);
  EXPECT_EQ(test::build(unset, geometryOptionsFor(unset, 1)).scene->stats().splitRefinements, 2);
  // Without a refinement budget the rule's ratio is kept, however many rays.
  const SceneDesc plain = longAndShortCurves(256, 256, 4, 0.15, 0.0);
  EXPECT_EQ(test::build(plain, geometryOptionsFor(plain, 1)).scene->stats().tracedSegments, 3u * 10u + 20u * 2u);
}

TEST(CurveSplit, CurvesDrawnWholeByTheBudgetOrRefinedAreHitWhereTheSplitOnesAre) {
  const SceneDesc full = longAndShortCurves(4, 4, 1, 0.0);
  const auto b = test::build(full, geometryOptionsFor(full, 1));
  // Drawn whole by the budget, and refined to a quarter of the ratio.
  for (const SceneDesc& other : {longAndShortCurves(4, 4, 1, 2.0), longAndShortCurves(64, 64, 1, 0.15, 0.05)}) {
    const auto a = test::build(other, geometryOptionsFor(other, 1));
    ASSERT_NE(a.scene->stats().tracedSegments, b.scene->stats().tracedSegments);
    int hits = 0, differ = 0;
    for (int i = 0; i < 3000; ++i) {
      // Rays down -z across all 23 tubes, at x inside the short ones.
      const float x = -0.14f + 0.28f * static_cast<float>((i * 7919) % 3000) / 3000.0f;
      const float y = -0.58f + 1.16f * static_cast<float>(i) / 3000.0f;
      const Ray r = test::ray(Vec3f(x, y, 5.0f), Vec3f(0.0f, 0.0f, -1.0f));
      SurfaceHit ha, hb;
      const bool fa = a.scene->intersect(r, ha), fb = b.scene->intersect(r, hb);
      differ += fa != fb;
      if (fa && fb) {
        ++hits;
        EXPECT_EQ(ha.curveIndex, hb.curveIndex);
        EXPECT_NEAR(ha.curveParam, hb.curveParam, 1e-4);
        EXPECT_NEAR(ha.distance, hb.distance, 1e-4f);
      }
    }
    EXPECT_GT(hits, 1000);
    EXPECT_LE(differ, 3) << "of " << hits << " hits";
  }
}

}  // namespace
}  // namespace ct
