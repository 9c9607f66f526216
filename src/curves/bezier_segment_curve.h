#pragma once
// A single Bezier piece of degree 1 to 3 over [0, 1] with its points held inline:
// what makeBezier builds for one piece. Hair scenes hold millions of such strands,
// and the general PiecewiseBezierCurve spends five heap blocks (464 bytes) on one;
// this answers every Curve query exactly as that class would for the same input.

#include "curves/curve.h"

#include <array>
#include <cstdint>
#include <span>

namespace ct {

/// The Bezier curve of 2 to 4 points over [0, 1], kind "bezier".
class BezierSegmentCurve final : public Curve {
 public:
  /// 2 to 4 points b_0..b_n (degree n = 1..3); another count CT_CHECKs.
  explicit BezierSegmentCurve(std::span<const Vec3> points);

  /// 1 (linear), 2 (quadratic) or 3 (cubic).
  int degree() const { return m_degree; }
  /// The Bezier points b_0..b_degree.
  std::span<const Vec3> points() const { return {m_points.data(), m_degree + std::size_t{1}}; }

  std::string_view kind() const override { return "bezier"; }
  Interval domain() const override { return {0.0, 1.0}; }
  CurveDerivs evaluate(double t, Side side = Side::Right) const override;
  std::vector<BezierPiece> bezierPieces() const override;
  std::optional<NativeForm> nativeForm() const override;
  std::vector<Vec3> controlPoints() const override;
  std::vector<double> controlParams() const override;
  std::unique_ptr<Curve> transformed(const Affine& a) const override;
  std::unique_ptr<Curve> clone() const override;

 private:
  std::array<Vec3, 4> m_points{};  ///< entries past the degree are unused and zero
  std::uint8_t m_degree = 1;
};

}  // namespace ct
