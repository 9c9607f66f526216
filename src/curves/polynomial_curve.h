#pragma once
// p(t) = C T_n(t): a polynomial curve given by its coefficient matrix.

#include "curves/curve.h"

namespace ct {

class PolynomialCurve final : public Curve {
 public:
  /// coefficients[k] is the column of C multiplying t^k (lowest power first).
  /// CurveError("coefficients", ...) if empty.
  explicit PolynomialCurve(std::vector<Vec3> coefficients, Interval domain = {0.0, 1.0});

  int degree() const { return static_cast<int>(m_coefficients.size()) - 1; }
  const std::vector<Vec3>& coefficients() const { return m_coefficients; }

  std::string_view kind() const override { return "polynomial"; }
  Interval domain() const override { return m_domain; }
  CurveDerivs evaluate(double t, Side side = Side::Right) const override;
  std::vector<BezierPiece> bezierPieces() const override;
  std::vector<Vec3> controlPoints() const override;  ///< the Bezier control points
  std::vector<double> controlParams() const override;
  std::unique_ptr<Curve> transformed(const Affine& a) const override;
  std::unique_ptr<Curve> clone() const override;

 private:
  std::vector<Vec3> m_coefficients;
  Interval m_domain;
};

}  // namespace ct
