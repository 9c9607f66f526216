#include "geometry/curve_lowering.h"

#include "curves/analysis.h"
#include "curves/check.h"
#include "curves/conversion.h"
#include "geometry/radius_profile.h"
#include "geometry/ribbon_frames.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace ct {

namespace {

using Shape = CurveDesc::Shape;
using Src = LoweringSource;

/// THE lowering table: one row per (shape, native basis); the first matching row
/// wins, a row with NativeKind::None catches every native kind not listed above it
/// for its shape. Embree 3.13 draws round, flat and normal-oriented curves in the
/// Bezier, B-spline, Catmull-Rom and Hermite bases and round, cone and flat curves
/// in the linear basis.
constexpr LoweringRule kLoweringTable[] = {
    {Shape::Round, NativeKind::Bezier, Src::Native, CurveBasis::Bezier, CurveStyle::Round,
     "native cubic Bezier: control points unchanged"},
    {Shape::Round, NativeKind::BSpline, Src::Native, CurveBasis::BSpline, CurveStyle::Round,
     "native uniform cubic B-spline: control points unchanged"},
    {Shape::Round, NativeKind::CatmullRom, Src::Native, CurveBasis::CatmullRom, CurveStyle::Round,
     "native uniform Catmull-Rom: points unchanged"},
    {Shape::Round, NativeKind::Hermite, Src::Native, CurveBasis::Hermite, CurveStyle::Round,
     "native cubic Hermite: points and tangents unchanged"},
    {Shape::Round, NativeKind::Linear, Src::Native, CurveBasis::Linear, CurveStyle::Round,
     "piecewise linear: cones with joint spheres are exactly the tube around it"},
    {Shape::Round, NativeKind::None, Src::CubicBezier, CurveBasis::Bezier, CurveStyle::Round,
     "converted to cubic Bezier (exact up to degree 3, else within the tolerance)"},

    {Shape::Flat, NativeKind::Bezier, Src::Native, CurveBasis::Bezier, CurveStyle::Flat,
     "native cubic Bezier"},
    {Shape::Flat, NativeKind::BSpline, Src::Native, CurveBasis::BSpline, CurveStyle::Flat,
     "native uniform cubic B-spline"},
    {Shape::Flat, NativeKind::CatmullRom, Src::Native, CurveBasis::CatmullRom, CurveStyle::Flat,
     "native uniform Catmull-Rom"},
    {Shape::Flat, NativeKind::Hermite, Src::Native, CurveBasis::Hermite, CurveStyle::Flat,
     "native cubic Hermite"},
    {Shape::Flat, NativeKind::Linear, Src::Native, CurveBasis::Linear, CurveStyle::Flat,
     "piecewise linear"},
    {Shape::Flat, NativeKind::None, Src::CubicBezier, CurveBasis::Bezier, CurveStyle::Flat,
     "converted to cubic Bezier"},

    {Shape::Ribbon, NativeKind::Bezier, Src::Native, CurveBasis::Bezier, CurveStyle::NormalOriented,
     "native cubic Bezier"},
    {Shape::Ribbon, NativeKind::BSpline, Src::Native, CurveBasis::BSpline,
     CurveStyle::NormalOriented, "native uniform cubic B-spline"},
    {Shape::Ribbon, NativeKind::CatmullRom, Src::Native, CurveBasis::CatmullRom,
     CurveStyle::NormalOriented, "native uniform Catmull-Rom"},
    {Shape::Ribbon, NativeKind::Hermite, Src::CubicBezier, CurveBasis::Bezier,
     CurveStyle::NormalOriented,
     "normal-oriented Hermite would also need normal derivatives; its Bezier form is exact"},
    {Shape::Ribbon, NativeKind::Linear, Src::CubicBezier, CurveBasis::Bezier,
     CurveStyle::NormalOriented, "no normal-oriented linear curves; degree elevation is exact"},
    {Shape::Ribbon, NativeKind::None, Src::CubicBezier, CurveBasis::Bezier,
     CurveStyle::NormalOriented, "converted to cubic Bezier"},

    {Shape::Polyline, NativeKind::Linear, Src::Native, CurveBasis::Linear, CurveStyle::Round,
     "piecewise linear: its own vertices"},
    {Shape::Polyline, NativeKind::None, Src::Polyline, CurveBasis::Linear, CurveStyle::Round,
     "adaptive polyline within the chord tolerance"},
};

CurveStyle polylineStyle(CurveDesc::PolylineStyle s) {
  switch (s) {
    case CurveDesc::PolylineStyle::Round: return CurveStyle::Round;
    case CurveDesc::PolylineStyle::Cone: return CurveStyle::Cone;
    case CurveDesc::PolylineStyle::Flat: return CurveStyle::Flat;
  }
  return CurveStyle::Round;
}

/// Control vertices before radii and normals: positions and the parameter each stands for.
struct RawVertices {
  std::vector<Vec3> points;
  std::vector<double> params;
  std::vector<Vec3> tangents;  ///< Hermite
  std::vector<std::uint32_t> indices;
  std::vector<ParamRange> ranges;
};

/// Parameters of the native control vertices (see NativeForm in curves/curve.h).
/// B-spline and Catmull-Rom vertex k sits at joint k-1 (its Greville abscissa for
/// uniform knots, the point it interpolates for Catmull-Rom); the outer ones are
/// extrapolated with the neighbouring spacing.
RawVertices fromNative(const NativeForm& nf) {
  RawVertices raw;
  const std::vector<double>& s = nf.segmentParams;
  const std::size_t m = nf.segmentCount();
  CT_CHECK(m >= 1);
  raw.points = nf.points;
  for (std::size_t i = 0; i < m; ++i) raw.ranges.push_back({s[i], s[i + 1]});
  switch (nf.basis) {
    case NativeForm::Basis::Linear:
    case NativeForm::Basis::Hermite:
      CT_CHECK(nf.points.size() == m + 1);
      raw.params = s;
      for (std::size_t i = 0; i < m; ++i) raw.indices.push_back(static_cast<std::uint32_t>(i));
      if (nf.basis == NativeForm::Basis::Hermite) {
        CT_CHECK(nf.tangents.size() == m + 1);
        raw.tangents = nf.tangents;
      }
      break;
    case NativeForm::Basis::Bezier:
      CT_CHECK(nf.points.size() == 3 * m + 1);
      for (std::size_t i = 0; i < m; ++i) {
        for (int j = 0; j < 3; ++j) raw.params.push_back(s[i] + (s[i + 1] - s[i]) * j / 3.0);
        raw.indices.push_back(static_cast<std::uint32_t>(3 * i));
      }
      raw.params.push_back(s[m]);
      break;
    case NativeForm::Basis::BSpline:
    case NativeForm::Basis::CatmullRom:
      CT_CHECK(nf.points.size() == m + 3);
      raw.params.push_back(s[0] - (s[1] - s[0]));
      for (std::size_t k = 0; k <= m; ++k) raw.params.push_back(s[k]);
      raw.params.push_back(s[m] + (s[m] - s[m - 1]));
      for (std::size_t i = 0; i < m; ++i) raw.indices.push_back(static_cast<std::uint32_t>(i));
      break;
  }
  return raw;
}

/// Four vertices per converted segment: segments stay independent, so curves that
/// are only C0 (or not even that, numerically) need no special care.
RawVertices fromCubics(const CubicConversion& conv) {
  RawVertices raw;
  for (const CubicSegment& seg : conv.segments) {
    raw.indices.push_back(static_cast<std::uint32_t>(raw.points.size()));
    for (int j = 0; j < 4; ++j) {
      raw.points.push_back(seg.p[static_cast<std::size_t>(j)]);
      raw.params.push_back(seg.t0 + (seg.t1 - seg.t0) * j / 3.0);
    }
    raw.ranges.push_back({seg.t0, seg.t1});
  }
  return raw;
}

RawVertices fromPolyline(const Polyline& pl) {
  RawVertices raw;
  CT_CHECK(pl.points.size() >= 2 && pl.params.size() == pl.points.size());
  raw.points = pl.points;
  raw.params = pl.params;
  for (std::size_t i = 0; i + 1 < pl.points.size(); ++i) {
    raw.indices.push_back(static_cast<std::uint32_t>(i));
    raw.ranges.push_back({pl.params[i], pl.params[i + 1]});
  }
  return raw;
}

double diagonalOf(const Curve& c) { return glm::length(curveBounds(c).diagonal()); }

}  // namespace

const LoweringRule& chooseLowering(CurveDesc::Shape shape, NativeKind native) {
  for (const LoweringRule& rule : kLoweringTable) {
    if (rule.shape == shape && (rule.native == native || rule.native == NativeKind::None)) return rule;
  }
  CT_CHECK(false && "lowering table has no row for this shape");
  return kLoweringTable[0];
}

NativeKind nativeKind(const Curve& c) {
  const std::optional<NativeForm> nf = c.nativeForm();
  if (!nf) return NativeKind::None;
  switch (nf->basis) {
    case NativeForm::Basis::Linear: return NativeKind::Linear;
    case NativeForm::Basis::Bezier: return NativeKind::Bezier;
    case NativeForm::Basis::BSpline: return NativeKind::BSpline;
    case NativeForm::Basis::CatmullRom: return NativeKind::CatmullRom;
    case NativeForm::Basis::Hermite: return NativeKind::Hermite;
  }
  return NativeKind::None;
}

std::string curveLabel(const CurveDesc& desc, std::uint32_t index) {
  std::ostringstream out;
  if (desc.name.empty()) {
    out << "curve #" << index;
  } else {
    out << "curve '" << desc.name << "'";
  }
  if (!desc.loc.file.empty()) {
    out << " (" << desc.loc.file;
    if (desc.loc.line > 0) out << ":" << desc.loc.line;
    out << ")";
  } else if (!desc.loc.path.empty()) {
    out << " (" << desc.loc.path << ")";
  }
  return out.str();
}

CurveBuffers lowerCurve(const CurveDesc& desc, std::uint32_t index) {
  const std::string who = curveLabel(desc, index);
  if (!desc.curve) throw std::invalid_argument(who + ": no curve");
  const Curve& curve = *desc.curve;
  const RadiusProfile radius(desc.radius, curve, who);

  const std::optional<NativeForm> native = curve.nativeForm();
  const NativeKind kind = nativeKind(curve);
  const LoweringRule& rule = chooseLowering(desc.shape, kind);

  CurveBuffers out;
  out.curveIndex = index;
  out.basis = rule.basis;
  out.style = desc.shape == Shape::Polyline ? polylineStyle(desc.polylineStyle) : rule.style;
  out.source = rule.source;

  RawVertices raw;
  switch (rule.source) {
    case Src::Native:
      raw = fromNative(*native);
      break;
    case Src::CubicBezier: {
      // Default tolerance: the library's 1e-4 of the diagonal, but never coarser
      // than 2% of the radius, so the deviation stays invisible on the tube.
      double tol = desc.tolerance;
      if (!(tol > 0.0)) tol = std::min(1e-4 * diagonalOf(curve), 0.02 * radius.maxValue());
      const CubicConversion conv = toCubicBeziers(curve, tol > 0.0 ? tol : 0.0);
      if (conv.segments.empty()) throw std::invalid_argument(who + ": conversion produced no segments");
      raw = fromCubics(conv);
      out.exact = conv.exact;
      out.maxError = conv.maxError;
      out.tolerance = conv.exact ? 0.0 : tol;
      break;
    }
    case Src::Polyline: {
      // The polyline shape shows its chords: 1e-3 of the diagonal unless given.
      const double tol = desc.tolerance > 0.0 ? desc.tolerance : 1e-3 * diagonalOf(curve);
      raw = fromPolyline(toPolyline(curve, tol));
      out.exact = false;
      out.maxError = tol;
      out.tolerance = tol;
      break;
    }
  }
  CT_CHECK(raw.points.size() == raw.params.size());
  CT_CHECK(!raw.indices.empty() && raw.indices.size() == raw.ranges.size());

  // Radii at the vertices' parameters. A B-spline's control vertices are the user's
  // control points (wrapped when closed), so per-point radii are taken as given.
  const bool bsplinePerPoint = out.basis == CurveBasis::BSpline &&
                               radius.kind() == RadiusSpec::Kind::PerPoint &&
                               !radius.perPointValues().empty() &&
                               raw.points.size() >= radius.perPointValues().size();
  out.vertices.reserve(raw.points.size());
  for (std::size_t k = 0; k < raw.points.size(); ++k) {
    double r = bsplinePerPoint ? radius.perPointValues()[k % radius.perPointValues().size()]
                               : radius.at(raw.params[k]);
    // Only the B-spline may have negative control radii (its blend stays >= 0).
    if (out.basis != CurveBasis::BSpline) r = std::max(r, 0.0);
    const Vec3& p = raw.points[k];
    out.vertices.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z),
                              static_cast<float>(r));
  }
  if (out.basis == CurveBasis::Hermite) {
    // Radius derivative with respect to the local u of the segment the vertex starts.
    const std::size_t m = raw.ranges.size();
    out.tangents.reserve(raw.tangents.size());
    for (std::size_t k = 0; k < raw.tangents.size(); ++k) {
      const ParamRange& rg = raw.ranges[std::min(k, m - 1)];
      const double dr = radius.derivative(raw.params[k]) * (rg.t1 - rg.t0);
      const Vec3& d = raw.tangents[k];
      out.tangents.emplace_back(static_cast<float>(d.x), static_cast<float>(d.y), static_cast<float>(d.z),
                                static_cast<float>(dr));
    }
  }
  if (out.style == CurveStyle::NormalOriented) {
    const std::vector<Vec3> n = ribbonNormals(curve, raw.params, desc.ribbonUp);
    out.normals.reserve(n.size());
    for (const Vec3& v : n) out.normals.emplace_back(glm::vec3(v), 0.0f);
  }
  out.indices = std::move(raw.indices);
  out.segmentRange = std::move(raw.ranges);
  if (out.basis == CurveBasis::Linear) {
    const std::size_t m = out.indices.size();
    out.flags.resize(m);
    for (std::size_t i = 0; i < m; ++i) {
      std::uint8_t f = 0;
      if (i > 0 && out.indices[i - 1] + 1 == out.indices[i]) f |= kNeighborLeft;
      if (i + 1 < m && out.indices[i] + 1 == out.indices[i + 1]) f |= kNeighborRight;
      out.flags[i] = f;
    }
  }
  out.minRadius = out.maxRadius = out.vertices.front().w;
  for (const glm::vec4& v : out.vertices) {
    out.minRadius = std::min(out.minRadius, static_cast<double>(v.w));
    out.maxRadius = std::max(out.maxRadius, static_cast<double>(v.w));
  }
  return out;
}

}  // namespace ct
