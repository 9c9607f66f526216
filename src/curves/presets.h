#pragma once
// Parametric presets that are not polynomial: circles, helices and the lecture's spiral.

#include "curves/curve.h"

#include <functional>

namespace ct {

/// An analytic curve given by a function returning position and derivatives,
/// followed by an affine frame (so transformed() stays exact).
class AnalyticCurve final : public Curve {
 public:
  using Function = std::function<CurveDerivs(double)>;
  AnalyticCurve(std::string kind, Function f, Interval domain, Affine frame = {});

  std::string_view kind() const override { return m_kind; }
  Interval domain() const override { return m_domain; }
  CurveDerivs evaluate(double t, Side side = Side::Right) const override;
  std::vector<Vec3> controlPoints() const override;  ///< the two end points
  std::vector<double> controlParams() const override;
  std::unique_ptr<Curve> transformed(const Affine& a) const override;
  std::unique_ptr<Curve> clone() const override;

 private:
  std::string m_kind;
  Function m_f;
  Interval m_domain;
  Affine m_frame;
};

/// Circle of the given radius around center in the plane with the given normal,
/// t in [0, 1] one full turn (arc length 2 pi r). CurveError("radius") if <= 0.
std::unique_ptr<Curve> makeCircle(const Vec3& center, double radius, const Vec3& normal = {0, 0, 1});

/// Helix around the z axis from center: (r cos 2pi t, r sin 2pi t, pitch t), t in [0, turns].
std::unique_ptr<Curve> makeHelix(const Vec3& center, double radius, double pitch, double turns);

/// The lecture's spiral p(t) = (t, cos t, sin t) over [t0, t1].
std::unique_ptr<Curve> makeSpiral(double t0, double t1);

}  // namespace ct
