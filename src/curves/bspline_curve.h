#pragma once
// B-splines of degree 1..5: de Boor evaluation, conversion to Bezier pieces by knot insertion.

#include "curves/curve.h"

namespace ct {

enum class KnotKind { Uniform, Clamped };

/// n+1 control points, degree p: n + p + 2 knots. Uniform: equally spaced with the
/// valid domain [k_p, k_{n+1}] mapped to [0, 1]; Clamped: 0 and 1 repeated p + 1
/// times, interior knots evenly spaced. CurveError("degree" | "points", ...) as the
/// constructor.
std::vector<double> makeKnots(KnotKind kind, std::size_t pointCount, int degree);

class BSplineCurve final : public Curve {
 public:
  /// CurveError("degree"|"points"|"knots"|"knots/j", ...) for degree outside 1..5, too
  /// few points, wrong knot count, non-finite or decreasing knots, a knot repeated more
  /// than degree + 1 times, or an empty valid domain [k_p, k_{n+1}] (which is the
  /// domain; explicit knots are used as given).
  /// closed: a periodic uniform B-spline of N >= 3 points and N segments over [0, 1];
  /// the first `degree` points are wrapped around (modulo N); `knots` must be empty,
  /// the uniform knots are generated here.
  BSplineCurve(std::vector<Vec3> points, int degree, std::vector<double> knots,
               bool closed = false);

  int degree() const { return m_degree; }
  const std::vector<double>& knots() const { return m_knots; }
  /// The effective (wrapped, for closed curves) control points used by de Boor.
  const std::vector<Vec3>& deBoorPoints() const { return m_deBoorPoints; }
  /// de Boor evaluation of the position only (independent of the Bezier pieces).
  Vec3 deBoor(double t) const;

  std::string_view kind() const override { return "bspline"; }
  Interval domain() const override;
  CurveDerivs evaluate(double t, Side side = Side::Right) const override;
  std::vector<double> joints() const override;
  std::vector<BezierPiece> bezierPieces() const override;
  /// Uniform cubic B-spline when the knots are uniform and degree is 3: segment i
  /// uses deBoorPoints()[i .. i+3] over [k_{3+i}, k_{4+i}].
  std::optional<NativeForm> nativeForm() const override;
  std::vector<Vec3> controlPoints() const override { return m_points; }
  /// Greville abscissae (k_{i+1} + ... + k_{i+p}) / p, ascending; for a closed curve
  /// those of the first N wrapped points (the first may be < 0: t is periodic).
  std::vector<double> controlParams() const override;
  std::unique_ptr<Curve> transformed(const Affine& a) const override;
  std::unique_ptr<Curve> clone() const override;

 private:
  std::vector<Vec3> m_points;
  std::vector<Vec3> m_deBoorPoints;
  int m_degree;
  std::vector<double> m_knots;
  bool m_closed;
  std::vector<BezierPiece> m_pieces;  ///< computed once by knot insertion
};

}  // namespace ct
