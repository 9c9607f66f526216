#pragma once
// Backend-neutral curve buffers: everything a ray-tracing backend needs to draw
// one CurveDesc (control vertices x y z r in a standard basis, segment indices,
// the global parameter range of each segment), plus exact double-precision
// evaluation of the segments *as drawn*, which hit shading and self-intersection
// handling use. Nothing here knows Embree; curve_lowering.h fills these buffers.

#include "curves/types.h"

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace ct {

/// The segment bases a backend is expected to know (Embree 3.13 knows all five).
enum class CurveBasis { Linear, Bezier, BSpline, Hermite, CatmullRom };

/// How the cross-section is drawn: a swept circle (Round), a ray-facing ribbon
/// (Flat), a ribbon oriented by per-vertex normals (NormalOriented), or, for the
/// linear basis only, truncated cones without joint spheres (Cone).
enum class CurveStyle { Round, Flat, NormalOriented, Cone };

/// Per-segment neighbour flags of linear curves (values match Embree's RTCCurveFlags).
inline constexpr std::uint8_t kNeighborLeft = 1;
inline constexpr std::uint8_t kNeighborRight = 2;

/// Global curve parameter range of one segment: t = t0 + u (t1 - t0) for local u in [0, 1].
struct ParamRange {
  double t0 = 0.0;
  double t1 = 1.0;
  double at(double u) const { return t0 + u * (t1 - t0); }
};

/// How a curve was lowered: which row of the lowering table, and its accuracy.
enum class LoweringSource { Native, CubicBezier, Polyline };

struct CurveBuffers {
  std::uint32_t curveIndex = 0;  ///< index into SceneDesc::curves
  CurveBasis basis = CurveBasis::Bezier;
  CurveStyle style = CurveStyle::Round;
  LoweringSource source = LoweringSource::Native;
  std::vector<glm::vec4> vertices;      ///< x, y, z, radius per control vertex
  std::vector<glm::vec4> tangents;      ///< Hermite only: d(x, y, z, r)/du per vertex
  std::vector<glm::vec4> normals;       ///< NormalOriented only: unit ribbon normal per vertex (w = 0;
                                        ///< four floats so a 16-byte load never reads past the end)
  std::vector<std::uint32_t> indices;   ///< first control vertex of each segment
  std::vector<std::uint8_t> flags;      ///< Linear only: kNeighborLeft | kNeighborRight per segment
  std::vector<ParamRange> segmentRange; ///< one per segment
  bool exact = true;        ///< false when the drawn curve only approximates the true one
  double maxError = 0.0;    ///< measured deviation of the approximation (world units)
  double tolerance = 0.0;   ///< the deviation asked for (0 when exact by construction)
  double minRadius = 0.0;   ///< smallest and largest vertex radius
  double maxRadius = 0.0;

  std::size_t segmentCount() const { return indices.size(); }
  /// Bytes held by the vertex, tangent, normal, index and flag buffers.
  std::size_t bytes() const;
};

/// No segments yet, and b's basis, curve, cross-section, source, error and radius bounds:
/// what a subset of b's segments starts from (e.g. the one segment of a moving hit).
CurveBuffers emptyLike(const CurveBuffers& b);

/// emptyLike(b) in the Bezier basis: what an exact re-cut of b into Bezier pieces
/// (curve_split, flat_tessellation) starts from.
CurveBuffers emptyBezierLike(const CurveBuffers& b);

/// A point of a drawn segment with derivatives with respect to the local u.
struct SegmentPoint {
  Vec3 p{0.0};
  Vec3 d1{0.0};
  Vec3 d2{0.0};
  double r = 0.0;
  double dr = 0.0;  ///< dr/du
};

/// The segment's cubic Bezier control points (x, y, z, r) in double precision,
/// whatever its basis (linear segments are degree-elevated). Exact: every basis
/// here is a fixed linear map of the Bezier one (lecture: G_to = G_from M_from M_to^-1).
std::array<glm::dvec4, 4> segmentBezier(const CurveBuffers& b, std::size_t segment);

/// Position, derivatives and radius of a segment at local u in [0, 1].
SegmentPoint evaluateSegment(const CurveBuffers& b, std::size_t segment, double u);
/// The same from the segment's Bezier points (segmentBezier), for callers that evaluate one segment often.
SegmentPoint evaluateBezierSegment(const std::array<glm::dvec4, 4>& bz, double u);

/// Interpolated ribbon normal (same basis as the vertices), not normalised;
/// zero unless style == NormalOriented.
Vec3 segmentNormal(const CurveBuffers& b, std::size_t segment, double u);

/// Local u of the point on the segment's axis closest to x (the foot of the
/// perpendicular), by Newton iteration on (x - p(u)) . p'(u) = 0 started at u0
/// and kept in [0, 1]. Used to turn a backend's approximate u into an exact one.
double projectOntoSegment(const CurveBuffers& b, std::size_t segment, const Vec3& x, double u0);
/// The same from the segment's Bezier points (segmentBezier).
double projectOntoBezier(const std::array<glm::dvec4, 4>& bz, const Vec3& x, double u0);

/// A foot of the perpendicular with the curve evaluated there.
struct BezierFoot {
  double u = 0.0;
  SegmentPoint point;
};
/// projectOntoBezier with the evaluation at the foot, which the hits need: the last
/// Newton evaluation is returned rather than repeated. Its u is within kFootTolerance of
/// the exact foot (the step that remains), where the float geometry cannot tell them apart.
BezierFoot footOnBezier(const std::array<glm::dvec4, 4>& bz, const Vec3& x, double u0);
inline constexpr double kFootTolerance = 1e-10;

/// Human-readable names for messages ("bezier", "round").
const char* basisName(CurveBasis basis);
const char* styleName(CurveStyle style);

}  // namespace ct
