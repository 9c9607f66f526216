#pragma once
// The radius r(t) of a curve's tube or ribbon (half-width), from a RadiusSpec:
// constant, linear taper over the domain, or piecewise linear through one value
// per control point placed at the curve's controlParams().

#include "curves/curve.h"
#include "scene/scene_desc.h"

#include <string>
#include <vector>

namespace ct {

class RadiusProfile {
 public:
  /// Throws std::invalid_argument (naming `who`) when the spec does not fit the
  /// curve: wrong value count, negative or non-finite values, all zero.
  RadiusProfile(const RadiusSpec& spec, const Curve& curve, const std::string& who);

  /// r(t). Outside the domain (phantom and B-spline control vertices) the taper and
  /// the first / last per-point piece are extended linearly, so that bases with linear
  /// precision (Bezier, B-spline, Catmull-Rom) reproduce a linear radius exactly.
  double at(double t) const;
  /// dr/dt (one-sided from the right at per-point breaks).
  double derivative(double t) const;
  /// Per-point radii given directly (PerPoint only), for bases whose control
  /// vertices are exactly the user's control points.
  const std::vector<double>& perPointValues() const { return m_values; }
  RadiusSpec::Kind kind() const { return m_kind; }
  double minValue() const { return m_min; }
  double maxValue() const { return m_max; }

 private:
  RadiusSpec::Kind m_kind;
  std::vector<double> m_values;
  std::vector<double> m_params;        ///< PerPoint: ascending breakpoints
  std::vector<double> m_sortedValues;  ///< PerPoint: values in breakpoint order
  Interval m_domain;
  double m_min = 0.0;
  double m_max = 0.0;
};

}  // namespace ct
