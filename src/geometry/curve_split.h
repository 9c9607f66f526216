#pragma once
// Splitting long cubic segments into shorter exact Bezier pieces before they
// reach the backend. The drawn curve does not change (de Casteljau / blossoming
// is exact up to the float rounding of the new control points), but Embree's
// bounds and its round-curve intersector work much better on pieces that are
// short compared with their radius and only slightly bent: measured on the
// strand field of bench/ (docs/performance.md, "Levers measured").
//
// The rule for one segment with Bezier points b0..b3 (x, y, z, r):
//   L     = |b1 - b0| + |b2 - b1| + |b3 - b2|       (>= arc length)
//   theta = angle(b1 - b0, b2 - b1) + angle(b2 - b1, b3 - b2)  (>= total turning)
//   k     = clamp(max(ceil(L / (lengthRatio * r_max)), ceil(theta / maxTurn)), 1, maxPieces)
// pieces of equal parameter length.
//
// Pieces pay only when enough rays are traced: a 1 spp preview of 10^6 single-segment
// strands built for 14.7 s with the full split to save 1 s of render (docs/performance.md,
// "Seventh session"). So the scene has a budget of piecesPerRay x the rays the render will
// trace for its extra pieces (k - 1 per segment), and spends it on the segments that ask
// for the most pieces: those with k >= k* are split, the others drawn whole, k* the
// smallest count whose segments fit the budget. The choice depends on the scene and the
// render only (integer counts), not on the thread count. The default, 0.15, had the
// shortest build + render of the budgets measured (0.02 to 1, and none) on single strands
// at N = 10^5 and 10^6, 1 and 16 spp.
//
// The other way round, a render of many rays through few long strands (16 spp of 10^4
// single strands) traces faster still with pieces shorter than the rule's: 6-10 % less
// build + render with a quarter or half of lengthRatio at N = 10^4 and 10^5, while hair-like
// strands of short segments gain nothing and lose little (docs/performance.md, "Eighth
// session"). So when the whole scene's extra pieces at lengthRatio / 2 (then / 4) still fit
// within refinePiecesPerRay x the expected rays (and the budget above), the build uses that
// finer ratio for every segment. The refinement's budget is a third of the split's: a finer
// level gains less per piece than the rule's own pieces do. Camera rays alone (debug, AO)
// gained nothing below 10^5 strands and lost up to 14 % at 10^3, so scenes refine by default
// only for the path tracer (GeometryDesc::splitRefinePiecesPerRay).

#include "geometry/curve_buffers.h"

#include <array>
#include <vector>

namespace ct {

/// When and how finely segments are split (GeometryOptions::split).
struct CurveSplit {
  bool enabled = true;
  double lengthRatio = 16.0;    ///< target piece length in units of the segment's largest radius
  double maxTurnDegrees = 30.0; ///< largest turning of the control polygon per piece
  int maxPieces = 16;           ///< per original segment
  double piecesPerRay = 0.15;   ///< the budget: extra pieces per expected ray; 0 = no limit
  /// The refinement's budget (above): extra pieces per expected ray a finer lengthRatio may
  /// cost; 0 = the rule's ratio always.
  double refinePiecesPerRay = 0.05;
  double expectedRays = 0.0;    ///< the rays the render will trace; 0 = unknown (no limit)
  /// Segments the rule gives fewer pieces are drawn whole: k* above, set by the scene
  /// build (splitThreshold); 2 = every segment the rule splits.
  int splitFrom = 2;
};

/// Segments per piece count the rule asks for (index k = pieces, 0..maxPieces), budget ignored.
using PieceHistogram = std::vector<std::size_t>;

/// The most times the refinement halves lengthRatio.
inline constexpr int kMaxRefinements = 2;

/// The histograms a scene build needs before it splits: one per refinement level j (the rule
/// with lengthRatio / 2^j), j = 0 ..; level 0 alone when the split cannot be refined
/// (no refinement budget, or no expected rays).
std::vector<PieceHistogram> emptyPieceHistograms(const CurveSplit& split);

/// Adds the rule's piece count of each of b's segments to the histogram of every level
/// (as made by emptyPieceHistograms); nothing for buffers splitForTracing leaves whole.
void countWantedPieces(const CurveBuffers& b, const CurveSplit& split, std::vector<PieceHistogram>& levels);

/// Extra pieces (k - 1 per segment) the segments of `histogram` ask for.
std::size_t extraPieces(const PieceHistogram& histogram);

/// k* for a scene whose segments want `histogram`: 2 within the budget (or without one),
/// maxPieces + 1 when not even the longest segments fit.
int splitThreshold(const PieceHistogram& histogram, const CurveSplit& split);

/// The split a scene whose segments want `levels` gets: `split` with lengthRatio halved
/// `refinements` times (the finest level within both budgets) or, with no refinement,
/// splitFrom = splitThreshold of level 0.
struct SplitChoice {
  CurveSplit split;
  int refinements = 0;
};
SplitChoice chooseSplit(const std::vector<PieceHistogram>& levels, const CurveSplit& split);

/// Pieces segment bz gets by the rule above (1 when splitting is disabled or k < splitFrom).
int splitPieceCount(const std::array<glm::dvec4, 4>& bz, const CurveSplit& split);

/// The buffers Embree should draw for b: b's segments split into cubic Bezier pieces
/// (vertices shared inside a segment, 3 k + 1 per segment) with their global parameter
/// ranges, same curve index and style. Returns empty buffers (no segments) when no
/// segment needs more than one piece, or when b is linear or normal-oriented (those
/// are drawn as lowered).
CurveBuffers splitForTracing(const CurveBuffers& b, const CurveSplit& split);

}  // namespace ct
