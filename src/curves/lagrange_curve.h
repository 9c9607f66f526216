#pragma once
// Lagrange interpolation of degree n through n+1 points at distinct parameters:
// the curve C = P A^-1 of the lecture, evaluated in barycentric form for stability.

#include "curves/curve.h"

namespace ct {

class LagrangeCurve final : public Curve {
 public:
  /// points.size() == params.size() >= 2, all finite; params pairwise distinct, else
  /// CurveError("params", "Lagrange parameters t_1 and t_3 are equal (0.5); parameters
  /// must be distinct") naming the first equal pair in index order. Params may be unsorted.
  LagrangeCurve(std::vector<Vec3> points, std::vector<double> params);

  int degree() const { return static_cast<int>(m_points.size()) - 1; }
  const std::vector<double>& params() const { return m_params; }

  std::string_view kind() const override { return "lagrange"; }
  Interval domain() const override;  ///< [min t_i, max t_i]
  CurveDerivs evaluate(double t, Side side = Side::Right) const override;
  std::vector<BezierPiece> bezierPieces() const override;
  std::optional<NativeForm> nativeForm() const override { return std::nullopt; }
  std::vector<Vec3> controlPoints() const override { return m_points; }
  std::vector<double> controlParams() const override { return m_params; }
  std::unique_ptr<Curve> transformed(const Affine& a) const override;
  std::unique_ptr<Curve> clone() const override;

 private:
  std::vector<Vec3> m_points;
  std::vector<double> m_params;
  std::vector<double> m_weights;  ///< barycentric weights 1 / prod_{j != i} (t_i - t_j), rescaled
  /// p', p'', p''' at the nodes (differentiation matrix applied to m_points):
  /// each derivative is itself interpolated barycentrically at the same nodes.
  std::vector<Vec3> m_d1, m_d2, m_d3;
};

}  // namespace ct
