#pragma once
// The interface every curve construction implements. The curve library knows
// nothing of Embree, JSON or the renderer; the layers above only use this
// interface and the free functions in analysis.h and conversion.h.

#include "curves/types.h"

#include <memory>
#include <optional>
#include <string_view>
#include <vector>

namespace ct {

/// Position and derivatives up to third order with respect to the curve parameter t.
struct CurveDerivs {
  Vec3 p{0.0};
  Vec3 d1{0.0};  ///< velocity s(t) = dp/dt
  Vec3 d2{0.0};  ///< acceleration d^2p/dt^2
  Vec3 d3{0.0};  ///< jerk d^3p/dt^3
};

/// Which piece answers at a joint: the one ending there (Left) or starting there (Right).
enum class Side { Left, Right };

/// One polynomial piece in Bernstein form over [t0, t1] of the global parameter:
/// p(t) = sum_i B_i^n(u) points[i] with u = (t - t0) / (t1 - t0).
struct BezierPiece {
  double t0 = 0.0;
  double t1 = 1.0;
  std::vector<Vec3> points;
  int degree() const { return static_cast<int>(points.size()) - 1; }
};

/// The standard cubic bases of the lecture (p(t) = G M T(t)), also Embree's native ones.
enum class CubicBasis { Bezier, BSpline, CatmullRom, Hermite, Lagrange };

/// A curve that *is* a chain of uniform segments in a standard basis, so a
/// backend with that basis can take the control points unchanged.
/// - Linear:     segment i uses points[i], points[i+1].
/// - Bezier:     segment i uses points[3i .. 3i+3].
/// - BSpline, CatmullRom: segment i uses points[i .. i+3].
/// - Hermite:    segment i uses points[i], points[i+1] and tangents[i], tangents[i+1]
///               (tangents are derivatives with respect to the segment's local u in [0,1]).
/// Segment i covers the global parameter range [segmentParams[i], segmentParams[i+1]].
struct NativeForm {
  enum class Basis { Linear, Bezier, BSpline, CatmullRom, Hermite } basis = Basis::Bezier;
  std::vector<Vec3> points;
  std::vector<Vec3> tangents;
  std::vector<double> segmentParams;
  std::size_t segmentCount() const { return segmentParams.empty() ? 0 : segmentParams.size() - 1; }
};

/// A parametric curve p(t), t in domain(), in 3D (2D curves have z = 0).
class Curve {
 public:
  virtual ~Curve() = default;

  /// The construction's name as used in scene files ("bezier", "cubic_spline", ...).
  virtual std::string_view kind() const = 0;
  virtual Interval domain() const = 0;
  /// Position and derivatives at t (clamped to the domain). At a joint, `side`
  /// selects the one-sided limit; elsewhere it is ignored.
  virtual CurveDerivs evaluate(double t, Side side = Side::Right) const = 0;
  Vec3 position(double t) const { return evaluate(t).p; }

  /// Parameters where polynomial pieces meet, strictly inside the domain, ascending.
  virtual std::vector<double> joints() const { return {}; }
  /// Exact Bernstein form of a (piecewise) polynomial curve, covering the
  /// domain in order; empty for curves that are not polynomial (circle, drag).
  virtual std::vector<BezierPiece> bezierPieces() const { return {}; }
  /// The curve as uniform segments of a standard cubic or linear basis, when it is one.
  virtual std::optional<NativeForm> nativeForm() const { return std::nullopt; }

  /// The control points as the user gave them (interpolated points for
  /// interpolating curves, the control polygon for approximating ones).
  virtual std::vector<Vec3> controlPoints() const = 0;
  /// Parameter associated with each control point: t_i for interpolating curves,
  /// Greville abscissae for Bezier and B-spline control points. Used to spread
  /// per-control-point attributes (radius) along the curve.
  virtual std::vector<double> controlParams() const = 0;

  /// This curve with the affine map applied to its defining data; evaluation
  /// commutes with it: transformed(a)->position(t) == a.applyPoint(position(t)).
  virtual std::unique_ptr<Curve> transformed(const Affine& a) const = 0;
  virtual std::unique_ptr<Curve> clone() const = 0;
};

}  // namespace ct
