#include "curves/bezier_segment_curve.h"

#include "curves/bezier.h"
#include "curves/check.h"

#include <algorithm>

namespace ct {

BezierSegmentCurve::BezierSegmentCurve(std::span<const Vec3> points) {
  CT_CHECK(points.size() >= 2 && points.size() <= m_points.size());
  std::copy(points.begin(), points.end(), m_points.begin());
  m_degree = static_cast<std::uint8_t>(points.size() - 1);
}

CurveDerivs BezierSegmentCurve::evaluate(double t, Side /*no joints*/) const {
  // The piecewise class maps t to u = (t - 0) / 1 and scales the derivatives by
  // powers of 1; all of that is exact, so evaluating at t itself gives the same bits.
  return evaluateBezier(points(), std::clamp(t, 0.0, 1.0));
}

std::vector<BezierPiece> BezierSegmentCurve::bezierPieces() const {
  return {BezierPiece{0.0, 1.0, controlPoints()}};
}

std::optional<NativeForm> BezierSegmentCurve::nativeForm() const {
  // Cubic and linear Bezier are native bases; a quadratic is not (makeBezier's rule).
  if (m_degree == 2) return std::nullopt;
  NativeForm nf;
  nf.basis = m_degree == 3 ? NativeForm::Basis::Bezier : NativeForm::Basis::Linear;
  nf.points = controlPoints();
  nf.segmentParams = {0.0, 1.0};
  return nf;
}

std::vector<Vec3> BezierSegmentCurve::controlPoints() const {
  const std::span<const Vec3> p = points();
  return {p.begin(), p.end()};
}

std::vector<double> BezierSegmentCurve::controlParams() const {
  // Greville abscissae of the Bezier points: j / n.
  std::vector<double> params(m_degree + std::size_t{1});
  for (std::size_t j = 0; j < params.size(); ++j)
    params[j] = static_cast<double>(j) / static_cast<double>(m_degree);
  return params;
}

std::unique_ptr<Curve> BezierSegmentCurve::transformed(const Affine& a) const {
  // Bernstein blending commutes with affine maps, so mapping the points is exact.
  std::array<Vec3, 4> moved{};
  const std::span<const Vec3> p = points();
  std::transform(p.begin(), p.end(), moved.begin(),
                 [&a](const Vec3& q) { return a.applyPoint(q); });
  return std::make_unique<BezierSegmentCurve>(std::span<const Vec3>(moved.data(), p.size()));
}

std::unique_ptr<Curve> BezierSegmentCurve::clone() const {
  return std::make_unique<BezierSegmentCurve>(*this);
}

}  // namespace ct
