#pragma once
// Lowering one CurveDesc to backend-neutral CurveBuffers. Every decision of
// "which basis and which cross-section does the backend draw" lives in the one
// table in curve_lowering.cpp (kLoweringTable).

#include "geometry/curve_buffers.h"
#include "scene/scene_desc.h"

#include <optional>
#include <string>

namespace ct {

/// The native basis of a curve as the table sees it (None: no nativeForm()).
enum class NativeKind { None, Linear, Bezier, BSpline, CatmullRom, Hermite };

/// One row of the lowering table.
struct LoweringRule {
  CurveDesc::Shape shape;
  NativeKind native;          ///< None in a rule means "any native kind not listed before"
  LoweringSource source;      ///< take the native form, convert to cubic Bezier, or make a polyline
  CurveBasis basis;
  CurveStyle style;           ///< for Polyline rules: overridden by CurveDesc::polylineStyle
  const char* why;
};

/// The rule that applies to a shape and native kind.
const LoweringRule& chooseLowering(CurveDesc::Shape shape, NativeKind native);

/// The curve's native kind (from nativeForm()).
NativeKind nativeKind(const Curve& c);

/// "curve 'name' (scene.json:12)" or "curve #3" for messages.
std::string curveLabel(const CurveDesc& desc, std::uint32_t index);

/// The buffers for one curve. Radius: Constant, Taper (linear in t over the domain)
/// and PerPoint (piecewise linear over controlParams()) are evaluated at each control
/// vertex's parameter (for Bezier vertices u = 0, 1/3, 2/3, 1 of the segment), which is
/// exact for a radius linear over the segment (linear precision of Bezier, uniform
/// B-spline and Catmull-Rom bases) and otherwise a smooth approximation that matches at
/// segment ends. Ribbon normals are the frame's normals at the same parameters, which
/// the backend blends with the curve's basis: close to the frame in between, not on it.
/// Throws std::invalid_argument naming the curve on bad input.
CurveBuffers lowerCurve(const CurveDesc& desc, std::uint32_t index);

}  // namespace ct
