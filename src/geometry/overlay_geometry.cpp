#include "geometry/overlay_geometry.h"

#include <glm/geometric.hpp>

#include <algorithm>

namespace ct {

OverlaySizes overlaySizes(const OverlayDesc& o, double curveMaxRadius) {
  OverlaySizes s;
  s.pointRadius = o.pointRadius > 0.0 ? o.pointRadius : 2.5 * curveMaxRadius;
  s.lineRadius = o.lineRadius > 0.0 ? o.lineRadius : 0.4 * curveMaxRadius;
  return s;
}

void appendOverlay(const CurveDesc& desc, std::uint32_t index, double curveMaxRadius,
                   OverlayGeometry& out) {
  const OverlayDesc& o = desc.overlay;
  if (!o.enabled || !desc.curve) return;
  const Curve& c = *desc.curve;
  const OverlaySizes size = overlaySizes(o, curveMaxRadius);
  const std::vector<Vec3> pts = c.controlPoints();
  std::vector<double> params = c.controlParams();
  params.resize(pts.size(), c.domain().lo);

  if (o.points && size.pointRadius > 0.0) {
    for (std::size_t i = 0; i < pts.size(); ++i) {
      out.spheres.push_back({pts[i], size.pointRadius, index, params[i], o.material});
    }
  }
  if (o.polygon && pts.size() >= 2 && size.lineRadius > 0.0) {
    out.chains.push_back({pts, params, size.lineRadius, index, o.material});
  }
  for (double t : o.velocityAt) {
    const CurveDerivs d = c.evaluate(t);
    const double speed = glm::length(d.d1);
    const double length = o.arrowScale * speed;
    if (!(length > 0.0) || !(size.lineRadius > 0.0)) continue;
    const Vec3 dir = d.d1 / speed;
    const double head = std::min(0.35 * length, 8.0 * size.lineRadius);
    const Vec3 neck = d.p + dir * (length - head);
    out.chains.push_back({{d.p, neck}, {t, t}, size.lineRadius, index, o.material});
    out.cones.push_back({neck, d.p + dir * length, 2.5 * size.lineRadius, index, t, o.material});
  }
}

}  // namespace ct
