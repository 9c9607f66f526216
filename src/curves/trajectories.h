#pragma once
// Curves "defined via laws of physics", parameterised by time in seconds over [0, duration].

#include "curves/curve.h"

namespace ct {

/// p(t) = p0 + v0 t + g t^2 / 2: exactly a quadratic, one Bezier piece over [0, duration]
/// with points p0, p0 + v0 T/2, p(T). Its controlPoints() are the start p0 and end p(T)
/// (params 0 and T). CurveError("duration") unless duration is finite and > 0,
/// CurveError("p0" | "v0" | "gravity") for non-finite vectors.
std::unique_ptr<Curve> makeBallistic(const Vec3& p0, const Vec3& v0, const Vec3& gravity,
                                     double duration);

/// Motion under gravity with linear drag a = g - k v (closed form):
/// v(t) = g/k + (v0 - g/k) e^{-kt}, p(t) = p0 + (g/k) t + (v0 - g/k)(1 - e^{-kt}) / k.
class DragTrajectory final : public Curve {
 public:
  /// drag k >= 0 (1/s; k == 0 is the ballistic limit, evaluated by series without
  /// dividing by k), duration > 0; CurveError("drag" | "duration" | "p0" | ...) otherwise.
  DragTrajectory(const Vec3& p0, const Vec3& v0, const Vec3& gravity, double drag, double duration);

  std::string_view kind() const override { return "drag_trajectory"; }
  Interval domain() const override { return {0.0, m_duration}; }
  CurveDerivs evaluate(double t, Side side = Side::Right) const override;
  std::vector<Vec3> controlPoints() const override;  ///< start and end point
  std::vector<double> controlParams() const override;
  std::unique_ptr<Curve> transformed(const Affine& a) const override;
  std::unique_ptr<Curve> clone() const override;

 private:
  Vec3 m_p0, m_v0, m_gravity;
  double m_drag, m_duration;
  Affine m_frame;  ///< applied after the physics (transformed())
};

}  // namespace ct
