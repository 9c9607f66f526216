#include "curves/bezier_segment_curve.h"
#include "curve_test_support.h"

#include "curves/piecewise_bezier_curve.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

namespace ct {
namespace {

/// Same bits, so that 0.0 and -0.0 (which compare equal) are told apart.
bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool sameBits(const Vec3& a, const Vec3& b) {
  return sameBits(a.x, b.x) && sameBits(a.y, b.y) && sameBits(a.z, b.z);
}
bool sameBits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!sameBits(a[i], b[i])) return false;
  return true;
}
bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!sameBits(a[i], b[i])) return false;
  return true;
}

/// The single-piece curve as makeBezier built it before BezierSegmentCurve existed,
/// written out independently: Greville parameters t0 + (t1 - t0) j / d with the last
/// one t1, and a native form only for the cubic and linear bases.
PiecewiseBezierCurve referenceCurve(const std::vector<Vec3>& points) {
  const std::size_t d = points.size() - 1;
  std::vector<double> params(points.size());
  for (std::size_t j = 0; j <= d; ++j)
    params[j] = j == d ? 1.0 : 0.0 + (1.0 - 0.0) * static_cast<double>(j) / static_cast<double>(d);
  std::optional<NativeForm> native;
  if (d == 3 || d == 1) {
    NativeForm nf;
    nf.basis = d == 3 ? NativeForm::Basis::Bezier : NativeForm::Basis::Linear;
    nf.points = points;
    nf.segmentParams = {0.0, 1.0};
    native = std::move(nf);
  }
  return PiecewiseBezierCurve("bezier", {BezierPiece{0.0, 1.0, points}}, points, params,
                              std::move(native));
}

void expectSameCurve(const Curve& c, const Curve& ref, int depth = 0) {
  EXPECT_EQ(c.kind(), ref.kind());
  EXPECT_TRUE(sameBits(c.domain().lo, ref.domain().lo));
  EXPECT_TRUE(sameBits(c.domain().hi, ref.domain().hi));
  EXPECT_EQ(c.joints(), ref.joints());
  EXPECT_TRUE(sameBits(c.controlPoints(), ref.controlPoints()));
  EXPECT_TRUE(sameBits(c.controlParams(), ref.controlParams()));

  const std::vector<BezierPiece> pieces = c.bezierPieces();
  const std::vector<BezierPiece> refPieces = ref.bezierPieces();
  ASSERT_EQ(pieces.size(), refPieces.size());
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    EXPECT_TRUE(sameBits(pieces[k].t0, refPieces[k].t0));
    EXPECT_TRUE(sameBits(pieces[k].t1, refPieces[k].t1));
    EXPECT_TRUE(sameBits(pieces[k].points, refPieces[k].points));
  }

  const std::optional<NativeForm> nf = c.nativeForm();
  const std::optional<NativeForm> refNf = ref.nativeForm();
  ASSERT_EQ(nf.has_value(), refNf.has_value());
  if (nf) {
    EXPECT_EQ(nf->basis, refNf->basis);
    EXPECT_TRUE(sameBits(nf->points, refNf->points));
    EXPECT_TRUE(sameBits(nf->tangents, refNf->tangents));
    EXPECT_TRUE(sameBits(nf->segmentParams, refNf->segmentParams));
  }

  // Inside, at both ends from both sides, and outside the domain (clamped).
  std::vector<double> ts{-1.0, -0.0, 0.0, 1e-300, 0.25, 1.0 / 3.0, 0.5, 0.999999, 1.0, 2.0};
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 50; ++i) ts.push_back(u(rng));
  for (double t : ts) {
    for (Side side : {Side::Left, Side::Right}) {
      const CurveDerivs a = c.evaluate(t, side);
      const CurveDerivs b = ref.evaluate(t, side);
      EXPECT_TRUE(sameBits(a.p, b.p)) << "t " << t;
      EXPECT_TRUE(sameBits(a.d1, b.d1)) << "t " << t;
      EXPECT_TRUE(sameBits(a.d2, b.d2)) << "t " << t;
      EXPECT_TRUE(sameBits(a.d3, b.d3)) << "t " << t;
    }
  }

  if (depth > 0) return;
  const Affine a{glm::dmat3(2.0, 0.5, 0.0, -0.5, 1.0, 0.25, 0.1, 0.0, 3.0), Vec3(1.0, -2.0, 0.5)};
  const std::unique_ptr<Curve> moved = c.transformed(a);
  EXPECT_EQ(typeid(*moved), typeid(c));
  expectSameCurve(*moved, *ref.transformed(a), depth + 1);
  const std::unique_ptr<Curve> copy = c.clone();
  EXPECT_EQ(typeid(*copy), typeid(c));
  expectSameCurve(*copy, *ref.clone(), depth + 1);
}

TEST(BezierSegmentCurve, MatchesPiecewiseCurveForRandomPoints) {
  std::mt19937 rng(31);
  for (std::size_t count = 2; count <= 4; ++count) {
    for (int trial = 0; trial < 20; ++trial) {
      const std::vector<Vec3> pts = test::randomPoints(rng, count, 3.0);
      SCOPED_TRACE("degree " + std::to_string(count - 1) + " trial " + std::to_string(trial));
      const BezierSegmentCurve c(pts);
      expectSameCurve(c, referenceCurve(pts));
    }
  }
}

TEST(BezierSegmentCurve, MatchesPiecewiseCurveForFixedPoints) {
  // A straight cubic, a point repeated (zero derivatives), signed zeros and large values.
  const std::vector<std::vector<Vec3>> cases{
      {Vec3(0.0), Vec3(1.0, 0.0, 0.0), Vec3(2.0, 0.0, 0.0), Vec3(3.0, 0.0, 0.0)},
      {Vec3(0.5, -0.5, 2.0), Vec3(0.5, -0.5, 2.0), Vec3(0.5, -0.5, 2.0)},
      {Vec3(-0.0, 0.0, -0.0), Vec3(1e8, -1e-8, 3.0)},
      {Vec3(-0.0), Vec3(0.1, 0.2, 0.3), Vec3(-0.0), Vec3(1e12, 0.0, -1e12)},
  };
  for (const std::vector<Vec3>& pts : cases) {
    SCOPED_TRACE("degree " + std::to_string(pts.size() - 1));
    expectSameCurve(BezierSegmentCurve(pts), referenceCurve(pts));
  }
}

TEST(BezierSegmentCurve, ReportsGrevilleParamsAndNativeBasis) {
  // Stated values as well, so that the reference above cannot share a mistake.
  const std::vector<Vec3> cubic{Vec3(0.0), Vec3(1.0), Vec3(2.0), Vec3(3.0)};
  const BezierSegmentCurve c3(cubic);
  EXPECT_EQ(c3.degree(), 3);
  EXPECT_EQ(c3.controlParams(), (std::vector<double>{0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0}));
  ASSERT_TRUE(c3.nativeForm().has_value());
  EXPECT_EQ(c3.nativeForm()->basis, NativeForm::Basis::Bezier);
  EXPECT_EQ(c3.nativeForm()->points, cubic);
  EXPECT_TRUE(c3.nativeForm()->tangents.empty());
  EXPECT_EQ(c3.nativeForm()->segmentCount(), 1u);

  const BezierSegmentCurve c2(std::vector<Vec3>{Vec3(0.0), Vec3(1.0), Vec3(2.0)});
  EXPECT_EQ(c2.controlParams(), (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_FALSE(c2.nativeForm().has_value());

  const BezierSegmentCurve c1(std::vector<Vec3>{Vec3(0.0), Vec3(1.0)});
  EXPECT_EQ(c1.controlParams(), (std::vector<double>{0.0, 1.0}));
  ASSERT_TRUE(c1.nativeForm().has_value());
  EXPECT_EQ(c1.nativeForm()->basis, NativeForm::Basis::Linear);
}

TEST(BezierSegmentCurve, ConstructorChecksPointCount) {
  EXPECT_THROW(BezierSegmentCurve(std::vector<Vec3>{Vec3(0.0)}), std::logic_error);
  EXPECT_THROW(BezierSegmentCurve(std::vector<Vec3>(5, Vec3(0.0))), std::logic_error);
}

TEST(BezierSegmentCurve, HoldsItsPointsInline) {
  // The point of the class: a vtable pointer, four points and a degree, no heap blocks.
  EXPECT_LE(sizeof(BezierSegmentCurve), sizeof(void*) + 4 * sizeof(Vec3) + 8);
}

TEST(BezierSegmentCurve, MakeBezierChoosesItForOnePieceUpToCubic) {
  std::mt19937 rng(5);
  for (std::size_t count = 2; count <= 4; ++count) {
    const std::vector<Vec3> pts = test::randomPoints(rng, count);
    for (int degree : {0, static_cast<int>(count) - 1}) {
      const std::unique_ptr<Curve> c = makeBezier(pts, degree);
      EXPECT_NE(dynamic_cast<const BezierSegmentCurve*>(c.get()), nullptr) << count << " points";
      expectSameCurve(*c, referenceCurve(pts));
    }
  }
  // One quartic piece, and several pieces, stay piecewise.
  const auto quartic = makeBezier(test::randomPoints(rng, 5));
  EXPECT_NE(dynamic_cast<const PiecewiseBezierCurve*>(quartic.get()), nullptr);
  for (int degree : {1, 2, 3}) {
    const auto chain =
        makeBezier(test::randomPoints(rng, 2 * static_cast<std::size_t>(degree) + 1), degree);
    EXPECT_NE(dynamic_cast<const PiecewiseBezierCurve*>(chain.get()), nullptr)
        << "degree " << degree;
  }
}

}  // namespace
}  // namespace ct
