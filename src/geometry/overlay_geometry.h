#pragma once
// The teaching overlay of a curve (OverlayDesc) as backend-neutral primitives:
// spheres at the control points, the control polygon as a chain of thin tubes,
// and velocity arrows s(t) = p'(t) (a tube shaft plus a cone head).

#include "scene/scene_desc.h"

#include <cstdint>
#include <vector>

namespace ct {

struct OverlaySphere {
  Vec3 center{0.0};
  double radius = 0.0;
  std::uint32_t curveIndex = 0;
  double param = 0.0;  ///< curve parameter it belongs to (control param, arrow t)
  int material = -1;
};

/// Consecutive tubes of one radius through points (round linear segments).
struct OverlayChain {
  std::vector<Vec3> points;
  std::vector<double> params;  ///< curve parameter per point
  double radius = 0.0;
  std::uint32_t curveIndex = 0;
  int material = -1;
};

/// A cone from a base disc to a tip (arrow head).
struct OverlayCone {
  Vec3 base{0.0};
  Vec3 tip{0.0};
  double baseRadius = 0.0;
  std::uint32_t curveIndex = 0;
  double param = 0.0;
  int material = -1;
};

struct OverlayGeometry {
  std::vector<OverlaySphere> spheres;
  std::vector<OverlayChain> chains;
  std::vector<OverlayCone> cones;
};

/// Sizes actually used (OverlayDesc's zeros resolved against the curve radius).
struct OverlaySizes {
  double pointRadius = 0.0;  ///< pointRadius or 2.5 x the largest curve radius
  double lineRadius = 0.0;   ///< lineRadius or 0.4 x the largest curve radius
};
OverlaySizes overlaySizes(const OverlayDesc& o, double curveMaxRadius);

/// Appends the overlay of one curve (nothing unless desc.overlay.enabled). An arrow
/// at t has length arrowScale |s(t)|, its head the last min(35 %, 8 line radii) of it
/// with base radius 2.5 line radii; a zero velocity draws no arrow.
void appendOverlay(const CurveDesc& desc, std::uint32_t index, double curveMaxRadius,
                   OverlayGeometry& out);

}  // namespace ct
