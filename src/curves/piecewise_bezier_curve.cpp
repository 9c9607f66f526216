#include "curves/piecewise_bezier_curve.h"

#include "curves/bezier.h"
#include "curves/bezier_segment_curve.h"
#include "curves/check.h"

#include <algorithm>
#include <cmath>

namespace ct {

PiecewiseBezierCurve::PiecewiseBezierCurve(std::string kind, std::vector<BezierPiece> pieces,
                                           std::vector<Vec3> controlPoints,
                                           std::vector<double> controlParams,
                                           std::optional<NativeForm> native)
    : m_kind(std::move(kind)),
      m_pieces(std::move(pieces)),
      m_controlPoints(std::move(controlPoints)),
      m_controlParams(std::move(controlParams)),
      m_native(std::move(native)) {
  // The constructions build these from validated input, so a violation is a bug.
  CT_CHECK(!m_pieces.empty());
  CT_CHECK(m_controlPoints.size() == m_controlParams.size());
  for (std::size_t k = 0; k < m_pieces.size(); ++k) {
    const BezierPiece& piece = m_pieces[k];
    CT_CHECK(!piece.points.empty());
    CT_CHECK(std::isfinite(piece.t0) && std::isfinite(piece.t1));
    CT_CHECK(piece.t0 < piece.t1);
    if (k > 0) CT_CHECK(m_pieces[k - 1].t1 == piece.t0);
  }
  if (m_native) {
    const NativeForm& nf = *m_native;
    CT_CHECK(nf.segmentCount() > 0);
    CT_CHECK(nf.segmentParams.front() == m_pieces.front().t0);
    CT_CHECK(nf.segmentParams.back() == m_pieces.back().t1);
  }
  // Drop the copies that controlPoints() and nativeForm() can rebuild exactly.
  if (m_native && m_native->tangents.empty() && m_native->points == m_controlPoints) {
    m_nativeOnControls = true;
    m_native->points = std::vector<Vec3>();  // a temporary, so the storage goes too
  }
  if (!m_controlPoints.empty() && m_controlPoints == controlsFromPieces(m_pieces)) {
    m_controlsArePieces = true;
    m_controlPoints = std::vector<Vec3>();
  }
}

std::vector<Vec3> PiecewiseBezierCurve::controlsFromPieces(const std::vector<BezierPiece>& pieces) {
  std::vector<Vec3> out;
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const std::vector<Vec3>& pts = pieces[k].points;
    // Pieces that do not share their joint points are not a chain: no such control list.
    if (k > 0 && (out.empty() || pts.front() != out.back())) return {};
    out.insert(out.end(), pts.begin() + (k > 0 ? 1 : 0), pts.end());
  }
  return out;
}

std::vector<Vec3> PiecewiseBezierCurve::controlPoints() const {
  return m_controlsArePieces ? controlsFromPieces(m_pieces) : m_controlPoints;
}

std::optional<NativeForm> PiecewiseBezierCurve::nativeForm() const {
  if (!m_native || !m_nativeOnControls) return m_native;
  NativeForm nf = *m_native;
  nf.points = controlPoints();
  return nf;
}

std::size_t PiecewiseBezierCurve::pieceAt(double t, Side side) const {
  // Pieces are contiguous, so the piece holding t is found from the start
  // parameters: Right takes the last piece with t0 <= t, Left the last with t0 < t.
  auto first = m_pieces.begin();
  auto it = side == Side::Right
                ? std::partition_point(first, m_pieces.end(),
                                       [t](const BezierPiece& p) { return p.t0 <= t; })
                : std::partition_point(first, m_pieces.end(),
                                       [t](const BezierPiece& p) { return p.t0 < t; });
  const auto index = static_cast<std::size_t>(it - first);
  return index == 0 ? 0 : index - 1;
}

Interval PiecewiseBezierCurve::domain() const {
  return {m_pieces.front().t0, m_pieces.back().t1};
}

CurveDerivs PiecewiseBezierCurve::evaluate(double t, Side side) const {
  const Interval dom = domain();
  t = std::clamp(t, dom.lo, dom.hi);
  const BezierPiece& piece = m_pieces[pieceAt(t, side)];
  // Chain rule for u = (t - t0) / h: d^k p / dt^k = h^-k d^k p / du^k.
  const double h = piece.t1 - piece.t0;
  const double invH = 1.0 / h;
  CurveDerivs r = evaluateBezier(piece.points, (t - piece.t0) * invH);
  r.d1 *= invH;
  r.d2 *= invH * invH;
  r.d3 *= invH * invH * invH;
  return r;
}

std::vector<double> PiecewiseBezierCurve::joints() const {
  std::vector<double> out;
  out.reserve(m_pieces.size() - 1);
  for (std::size_t k = 1; k < m_pieces.size(); ++k) out.push_back(m_pieces[k].t0);
  return out;
}

std::unique_ptr<Curve> PiecewiseBezierCurve::transformed(const Affine& a) const {
  // Bernstein (and every other sum-to-one) blending commutes with affine maps,
  // so mapping the points is exact; tangents are differences and ignore the offset.
  std::vector<BezierPiece> pieces = m_pieces;
  for (BezierPiece& piece : pieces)
    for (Vec3& p : piece.points) p = a.applyPoint(p);
  std::vector<Vec3> controls = controlPoints();
  for (Vec3& p : controls) p = a.applyPoint(p);
  std::optional<NativeForm> native = nativeForm();
  if (native) {
    for (Vec3& p : native->points) p = a.applyPoint(p);
    for (Vec3& v : native->tangents) v = a.applyVector(v);
  }
  return std::make_unique<PiecewiseBezierCurve>(m_kind, std::move(pieces), std::move(controls),
                                                m_controlParams, std::move(native));
}

std::unique_ptr<Curve> PiecewiseBezierCurve::clone() const {
  return std::make_unique<PiecewiseBezierCurve>(*this);
}

namespace {

void requireFinite(const std::vector<Vec3>& points) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw CurveError("points/" + std::to_string(i),
                       "point " + std::to_string(i) + " has a non-finite coordinate");
  }
}

}  // namespace

std::unique_ptr<Curve> makeBezier(std::vector<Vec3> points, int degree) {
  if (points.size() < 2)
    throw CurveError("points", "a Bezier curve needs at least 2 points, got " +
                                   std::to_string(points.size()));
  if (degree < 0)
    throw CurveError("degree", "a Bezier degree must be positive, got " + std::to_string(degree));
  requireFinite(points);
  const std::size_t count = points.size();
  const std::size_t d = degree == 0 ? count - 1 : static_cast<std::size_t>(degree);
  if ((count - 1) % d != 0)
    throw CurveError("points", "a piecewise Bezier of degree " + std::to_string(d) + " needs " +
                                   std::to_string(d) + "k+1 points, got " +
                                   std::to_string(count));
  const std::size_t pieceCount = (count - 1) / d;
  if (pieceCount == 1 && d <= 3) return std::make_unique<BezierSegmentCurve>(points);
  const auto K = static_cast<double>(pieceCount);

  std::vector<BezierPiece> pieces(pieceCount);
  std::vector<double> params(count);
  std::vector<double> bounds(pieceCount + 1);
  for (std::size_t k = 0; k <= pieceCount; ++k) bounds[k] = static_cast<double>(k) / K;
  for (std::size_t k = 0; k < pieceCount; ++k) {
    BezierPiece& piece = pieces[k];
    piece.t0 = bounds[k];
    piece.t1 = bounds[k + 1];
    piece.points.assign(points.begin() + static_cast<std::ptrdiff_t>(k * d),
                        points.begin() + static_cast<std::ptrdiff_t>((k + 1) * d + 1));
    // Greville abscissae of a Bezier piece are j / d, mapped onto the piece's range.
    for (std::size_t j = 0; j <= d; ++j)
      params[k * d + j] = j == d ? piece.t1
                                 : piece.t0 + (piece.t1 - piece.t0) * static_cast<double>(j) /
                                                  static_cast<double>(d);
  }

  std::optional<NativeForm> native;
  if (d == 3 || d == 1) {
    NativeForm nf;
    nf.basis = d == 3 ? NativeForm::Basis::Bezier : NativeForm::Basis::Linear;
    nf.points = points;
    nf.segmentParams = bounds;
    native = std::move(nf);
  }
  return std::make_unique<PiecewiseBezierCurve>("bezier", std::move(pieces), std::move(points),
                                                std::move(params), std::move(native));
}

std::unique_ptr<Curve> makeHermite(const Vec3& p0, const Vec3& p1, const Vec3& s0, const Vec3& s1) {
  // Hermite -> Bezier: b1 = p0 + s0/3 and b2 = p1 - s1/3, since a cubic Bezier
  // has end derivatives 3(b1 - b0) and 3(b3 - b2).
  BezierPiece piece;
  piece.t0 = 0.0;
  piece.t1 = 1.0;
  requireFinite({p0, p1});
  for (const Vec3& s : {s0, s1})
    if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.z))
      throw CurveError("tangents", "a Hermite tangent has a non-finite coordinate");
  piece.points = {p0, p0 + s0 / 3.0, p1 - s1 / 3.0, p1};
  NativeForm nf;
  nf.basis = NativeForm::Basis::Hermite;
  nf.points = {p0, p1};
  nf.tangents = {s0, s1};
  nf.segmentParams = {0.0, 1.0};
  return std::make_unique<PiecewiseBezierCurve>("hermite", std::vector<BezierPiece>{piece},
                                                std::vector<Vec3>{p0, p1},
                                                std::vector<double>{0.0, 1.0}, std::move(nf));
}

}  // namespace ct
