#include "geometry/curve_split.h"

#include "geometry/flat_tessellation.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace ct {

namespace {

bool splittable(const CurveBuffers& b, const CurveSplit& split) {
  return split.enabled && b.basis != CurveBasis::Linear && b.style != CurveStyle::NormalOriented &&
         b.style != CurveStyle::Cone;
}

double angleBetween(const Vec3& a, const Vec3& b) {
  const double la = glm::length(a), lb = glm::length(b);
  if (!(la > 0.0) || !(lb > 0.0)) return 0.0;
  return std::acos(std::clamp(glm::dot(a, b) / (la * lb), -1.0, 1.0));
}

/// Pieces by the rule alone (no budget).
int rulePieceCount(const std::array<glm::dvec4, 4>& bz, const CurveSplit& split) {
  if (!split.enabled || split.maxPieces <= 1) return 1;
  const Vec3 l0 = Vec3(bz[1]) - Vec3(bz[0]), l1 = Vec3(bz[2]) - Vec3(bz[1]), l2 = Vec3(bz[3]) - Vec3(bz[2]);
  const double length = glm::length(l0) + glm::length(l1) + glm::length(l2);
  const double r = std::max({bz[0].w, bz[1].w, bz[2].w, bz[3].w});
  double k = 1.0;
  if (split.lengthRatio > 0.0 && r > 0.0) k = std::max(k, std::ceil(length / (split.lengthRatio * r)));
  if (split.maxTurnDegrees > 0.0) {
    const double turn = angleBetween(l0, l1) + angleBetween(l1, l2);
    k = std::max(k, std::ceil(turn / (split.maxTurnDegrees * 3.14159265358979323846 / 180.0)));
  }
  if (!std::isfinite(k)) k = split.maxPieces;
  return static_cast<int>(std::clamp(k, 1.0, static_cast<double>(split.maxPieces)));
}

}  // namespace

int splitPieceCount(const std::array<glm::dvec4, 4>& bz, const CurveSplit& split) {
  const int k = rulePieceCount(bz, split);
  return k < split.splitFrom ? 1 : k;
}

std::vector<PieceHistogram> emptyPieceHistograms(const CurveSplit& split) {
  const bool refinable = split.refinePiecesPerRay > 0.0 && split.expectedRays > 0.0 && split.lengthRatio > 0.0;
  const auto bins = static_cast<std::size_t>(std::max(split.maxPieces, 1)) + 1;
  return std::vector<PieceHistogram>(refinable ? kMaxRefinements + 1 : 1, PieceHistogram(bins, 0));
}

void countWantedPieces(const CurveBuffers& b, const CurveSplit& split, std::vector<PieceHistogram>& levels) {
  if (!splittable(b, split)) return;
  // The rule of each level, on the stack: this runs once per curve of the scene.
  std::array<CurveSplit, kMaxRefinements + 1> rules;
  const std::size_t n = std::min(levels.size(), rules.size());
  rules[0] = split;
  for (std::size_t j = 1; j < n; ++j) {
    rules[j] = rules[j - 1];
    rules[j].lengthRatio /= 2.0;
  }
  for (std::size_t s = 0; s < b.segmentCount(); ++s) {
    const std::array<glm::dvec4, 4> bz = segmentBezier(b, s);
    for (std::size_t j = 0; j < n; ++j) {
      ++levels[j].at(static_cast<std::size_t>(rulePieceCount(bz, rules[j])));
    }
  }
}

std::size_t extraPieces(const PieceHistogram& histogram) {
  std::size_t extra = 0;
  for (std::size_t k = 2; k < histogram.size(); ++k) extra += histogram[k] * (k - 1);
  return extra;
}

int splitThreshold(const PieceHistogram& histogram, const CurveSplit& split) {
  if (!(split.piecesPerRay > 0.0) || !(split.expectedRays > 0.0)) return 2;
  const double budget = split.piecesPerRay * split.expectedRays;
  double extra = 0.0;
  int from = static_cast<int>(histogram.size());
  for (int k = from - 1; k >= 2; --k) {
    const std::size_t count = histogram[static_cast<std::size_t>(k)];
    if (count == 0) continue;  // k* is a count some segment has (or 2, or maxPieces + 1)
    extra += static_cast<double>(count) * (k - 1);
    if (extra > budget) return from;
    from = k;
  }
  return 2;
}

SplitChoice chooseSplit(const std::vector<PieceHistogram>& levels, const CurveSplit& split) {
  SplitChoice choice{split, 0};
  if (levels.empty()) return choice;
  // Finer levels never ask for fewer pieces (halving the ratio cannot lower a ceil), so the
  // first level over a budget ends the search.
  const bool budgeted = split.piecesPerRay > 0.0 && split.expectedRays > 0.0;
  const double perRay = budgeted ? std::min(split.refinePiecesPerRay, split.piecesPerRay) : split.refinePiecesPerRay;
  const double refineBudget = perRay * split.expectedRays;
  for (std::size_t j = 1; j < levels.size(); ++j) {
    if (static_cast<double>(extraPieces(levels[j])) > refineBudget) break;
    choice.refinements = static_cast<int>(j);
  }
  for (int j = 0; j < choice.refinements; ++j) choice.split.lengthRatio /= 2.0;
  choice.split.splitFrom = choice.refinements > 0 ? 2 : splitThreshold(levels[0], split);
  return choice;
}

CurveBuffers splitForTracing(const CurveBuffers& b, const CurveSplit& split) {
  CurveBuffers out;
  if (!splittable(b, split)) return out;
  const std::size_t m = b.segmentCount();
  std::vector<int> pieces(m);
  bool any = false;
  for (std::size_t s = 0; s < m; ++s) {
    pieces[s] = splitPieceCount(segmentBezier(b, s), split);
    any = any || pieces[s] > 1;
  }
  if (!any) return out;
  out = emptyBezierLike(b);
  std::size_t total = 0;
  for (int k : pieces) total += static_cast<std::size_t>(k);
  out.vertices.reserve(3 * total + m);
  out.indices.reserve(total);
  out.segmentRange.reserve(total);
  auto push = [&](const glm::dvec4& v) { out.vertices.emplace_back(glm::vec4(v)); };
  for (std::size_t s = 0; s < m; ++s) {
    const std::array<glm::dvec4, 4> bz = segmentBezier(b, s);
    const int k = pieces[s];
    const ParamRange& range = b.segmentRange[s];
    push(bz[0]);
    for (int j = 0; j < k; ++j) {
      const double u0 = static_cast<double>(j) / k, u1 = static_cast<double>(j + 1) / k;
      std::array<glm::dvec4, 4> piece = bezierPiece(bz, u0, u1);
      if (j + 1 == k) piece[3] = bz[3];  // end exactly where the segment ends
      out.indices.push_back(static_cast<std::uint32_t>(out.vertices.size() - 1));
      push(piece[1]);
      push(piece[2]);
      push(piece[3]);
      out.segmentRange.push_back({range.at(u0), j + 1 == k ? range.t1 : range.at(u1)});
    }
  }
  return out;
}

}  // namespace ct
