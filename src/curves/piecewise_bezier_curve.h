#pragma once
// The common representation of piecewise polynomial constructions: a chain of
// Bezier pieces (any degree, each over its own [t0, t1]) plus the data the
// user gave (control points and their parameters) and, when the construction
// is one, its native cubic form. Bezier, Hermite, splines, Catmull-Rom and the
// ballistic trajectory are all built as one of these (a Bezier of one piece up to
// degree 3 as the smaller BezierSegmentCurve instead).

#include "curves/curve.h"

#include <string>

namespace ct {

class PiecewiseBezierCurve final : public Curve {
 public:
  /// pieces must be non-empty, each with at least one point, and contiguous
  /// (pieces[k].t1 == pieces[k+1].t0 exactly, t0 < t1); controlParams has one entry
  /// per control point; a native form must span the same domain. Violations CT_CHECK.
  PiecewiseBezierCurve(std::string kind, std::vector<BezierPiece> pieces,
                       std::vector<Vec3> controlPoints, std::vector<double> controlParams,
                       std::optional<NativeForm> native = std::nullopt);

  const std::vector<BezierPiece>& pieces() const { return m_pieces; }
  /// Index of the piece containing t (the later one at a joint for Side::Right).
  std::size_t pieceAt(double t, Side side = Side::Right) const;

  std::string_view kind() const override { return m_kind; }
  Interval domain() const override;
  CurveDerivs evaluate(double t, Side side = Side::Right) const override;
  std::vector<double> joints() const override;
  std::vector<BezierPiece> bezierPieces() const override { return m_pieces; }
  std::optional<NativeForm> nativeForm() const override;
  std::vector<Vec3> controlPoints() const override;
  std::vector<double> controlParams() const override { return m_controlParams; }
  std::unique_ptr<Curve> transformed(const Affine& a) const override;
  std::unique_ptr<Curve> clone() const override;

 private:
  /// The pieces' points in order with each joint once, or empty when pieces do not share joints.
  static std::vector<Vec3> controlsFromPieces(const std::vector<BezierPiece>& pieces);

  std::string m_kind;
  std::vector<BezierPiece> m_pieces;
  // What the user gave is often already held once: a Bezier's control points are its
  // pieces' points, a Catmull-Rom's native points are its control points. Such copies are
  // not kept but rebuilt on request (10^5 hair strands: about 40 % of the curves' memory).
  std::vector<Vec3> m_controlPoints;  ///< empty when m_controlsArePieces
  std::vector<double> m_controlParams;
  std::optional<NativeForm> m_native;  ///< points empty when m_nativeOnControls
  bool m_controlsArePieces = false;    ///< control points = the pieces' points, joints once
  bool m_nativeOnControls = false;     ///< native points = the control points
};

/// A Bezier curve of degree points.size() - 1 over [0, 1] (degree == 0 means
/// that), or with degree d and k*d + 1 points a piecewise Bezier of k pieces
/// sharing end points, piece k over [k/K, (k+1)/K]. CurveError("points", ...)
/// when the count does not fit the degree. A single piece of degree 1 to 3 is a
/// BezierSegmentCurve, anything else a PiecewiseBezierCurve.
std::unique_ptr<Curve> makeBezier(std::vector<Vec3> points, int degree = 0);

/// Hermite cubic from end points p0, p1 and end derivatives s0, s1 over [0, 1]
/// (geometry (p0, p3, s0, s3) of M_H). Control points are {p0, p1}.
std::unique_ptr<Curve> makeHermite(const Vec3& p0, const Vec3& p1, const Vec3& s0, const Vec3& s1);

}  // namespace ct
