#include "curve_test_support.h"
#include "curves/basis_matrices.h"

#include "curves/bezier.h"

#include <gtest/gtest.h>

#include <random>

namespace ct {
namespace {

constexpr CubicBasis kAllBases[] = {CubicBasis::Bezier, CubicBasis::BSpline, CubicBasis::CatmullRom,
                                    CubicBasis::Hermite, CubicBasis::Lagrange};

void expectMatrixNear(const Matrix4& a, const double (&b)[4][4], double tol) {
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(a.m[i][j], b[i][j], tol) << "entry " << i << "," << j;
}

std::array<Vec3, 4> randomGeometry(std::mt19937& rng) {
  std::uniform_real_distribution<double> d(-3.0, 3.0);
  std::array<Vec3, 4> g;
  for (Vec3& p : g) p = Vec3(d(rng), d(rng), d(rng));
  return g;
}

// The matrices as printed in the lecture (rows as printed).
TEST(BasisMatrices, LagrangeMatchesLecture) {
  const double ml[4][4] = {{1, -5.5, 9, -4.5}, {0, 9, -22.5, 13.5}, {0, -4.5, 18, -13.5},
                           {0, 1, -4.5, 4.5}};
  expectMatrixNear(basisMatrix(CubicBasis::Lagrange), ml, 0.0);
}

TEST(BasisMatrices, BezierMatchesLecture) {
  const double mb[4][4] = {{1, -3, 3, -1}, {0, 3, -6, 3}, {0, 0, 3, -3}, {0, 0, 0, 1}};
  expectMatrixNear(basisMatrix(CubicBasis::Bezier), mb, 0.0);
}

TEST(BasisMatrices, HermiteMatchesLecture) {
  const double mh[4][4] = {{1, 0, -3, 2}, {0, 0, 3, -2}, {0, 1, -2, 1}, {0, 0, -1, 1}};
  expectMatrixNear(basisMatrix(CubicBasis::Hermite), mh, 0.0);
}

TEST(BasisMatrices, LagrangeIsInverseOfVandermonde) {
  // A has columns T(t_i) for t_i = 0, 1/3, 2/3, 1 (lecture); M_L = A^-1.
  const double ts[4] = {0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0};
  Matrix4 a;
  for (int col = 0; col < 4; ++col)
    for (int row = 0; row < 4; ++row) a.m[row][col] = std::pow(ts[col], row);
  // Invert A by Gauss-Jordan elimination written here, independent of ct::inverse.
  double aug[4][8];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 8; ++j) aug[i][j] = j < 4 ? a.m[i][j] : (j - 4 == i ? 1.0 : 0.0);
  for (int c = 0; c < 4; ++c) {
    int p = c;
    for (int r = c + 1; r < 4; ++r)
      if (std::abs(aug[r][c]) > std::abs(aug[p][c])) p = r;
    for (int j = 0; j < 8; ++j) std::swap(aug[c][j], aug[p][j]);
    const double piv = aug[c][c];
    for (int j = 0; j < 8; ++j) aug[c][j] /= piv;
    for (int r = 0; r < 4; ++r)
      if (r != c) {
        const double f = aug[r][c];
        for (int j = 0; j < 8; ++j) aug[r][j] -= f * aug[c][j];
      }
  }
  double inv[4][4];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) inv[i][j] = aug[i][j + 4];
  expectMatrixNear(basisMatrix(CubicBasis::Lagrange), inv, 1e-12);
  // ct::inverse agrees as well.
  expectMatrixNear(inverse(a), inv, 1e-12);
}

TEST(BasisMatrices, BSplineAndCatmullRomClosedForms) {
  // Uniform cubic B-spline blending functions and Catmull-Rom (tension 1/2), written out.
  for (int s = 0; s <= 20; ++s) {
    const double t = s / 20.0, u = 1.0 - t;
    const auto b = blendingFunctions(CubicBasis::BSpline, t);
    EXPECT_NEAR(b[0], u * u * u / 6.0, 1e-15);
    EXPECT_NEAR(b[1], (3 * t * t * t - 6 * t * t + 4) / 6.0, 1e-15);
    EXPECT_NEAR(b[2], (-3 * t * t * t + 3 * t * t + 3 * t + 1) / 6.0, 1e-15);
    EXPECT_NEAR(b[3], t * t * t / 6.0, 1e-15);
  }
  // Catmull-Rom: segment p1 -> p2 interpolates both with tangents (p2 - p0)/2, (p3 - p1)/2.
  std::mt19937 rng(21);
  const auto g = randomGeometry(rng);
  test::expectComponentsNear(evaluateCubic(CubicBasis::CatmullRom, g, 0.0), g[1], 1e-15);
  test::expectComponentsNear(evaluateCubic(CubicBasis::CatmullRom, g, 1.0), g[2], 1e-15);
  const double h = 1e-6;
  const auto deriv = [&](double t) {
    return (evaluateCubic(CubicBasis::CatmullRom, g, t + h) -
            evaluateCubic(CubicBasis::CatmullRom, g, t - h)) /
           (2 * h);
  };
  test::expectComponentsNear(deriv(0.0), 0.5 * (g[2] - g[0]), 1e-8);
  test::expectComponentsNear(deriv(1.0), 0.5 * (g[3] - g[1]), 1e-8);
  // B-spline: segment starts at (p0 + 4 p1 + p2) / 6.
  test::expectComponentsNear(evaluateCubic(CubicBasis::BSpline, g, 0.0), (g[0] + 4.0 * g[1] + g[2]) / 6.0, 1e-15);
  test::expectComponentsNear(evaluateCubic(CubicBasis::BSpline, g, 1.0), (g[1] + 4.0 * g[2] + g[3]) / 6.0, 1e-15);
}

TEST(BasisMatrices, BlendingFunctionsSumToOne) {
  // Hermite's tangent weights are not position weights: only b_0 + b_1 (the
  // weights of the points) sum to one there.
  for (CubicBasis basis : kAllBases)
    for (int s = 0; s <= 1000; ++s) {
      const double t = s / 1000.0;
      const auto b = blendingFunctions(basis, t);
      const double sum = basis == CubicBasis::Hermite ? b[0] + b[1] : b[0] + b[1] + b[2] + b[3];
      EXPECT_NEAR(sum, 1.0, 1e-14) << "basis " << static_cast<int>(basis) << " t " << t;
    }
}

TEST(BasisMatrices, BezierBlendingIsBernstein) {
  for (int s = 0; s <= 50; ++s) {
    const double t = s / 50.0;
    const auto b = blendingFunctions(CubicBasis::Bezier, t);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(b[i], bernstein(3, i, t), 1e-15);
  }
}

TEST(BasisMatrices, LagrangeBlendingInterpolates) {
  const double ts[4] = {0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0};
  for (int j = 0; j < 4; ++j) {
    const auto b = blendingFunctions(CubicBasis::Lagrange, ts[j]);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(b[i], i == j ? 1.0 : 0.0, 1e-14);
  }
}

TEST(BasisMatrices, ConvertGeometryRoundTripsAndEvaluatesIdentically) {
  std::mt19937 rng(22);
  for (CubicBasis from : kAllBases)
    for (CubicBasis to : kAllBases) {
      const auto g = randomGeometry(rng);
      const auto converted = convertGeometry(from, g, to);
      for (int s = 0; s <= 20; ++s) {
        const double t = s / 20.0;
        test::expectComponentsNear(evaluateCubic(to, converted, t), evaluateCubic(from, g, t), 1e-11);
      }
      const auto back = convertGeometry(to, converted, from);
      for (int i = 0; i < 4; ++i) test::expectComponentsNear(back[i], g[i], 1e-11);
    }
}

TEST(BasisMatrices, ConvertLagrangeToBezierInterpolates) {
  // The Bezier form of the Lagrange cubic passes through the geometry at t = i/3.
  std::mt19937 rng(23);
  const auto g = randomGeometry(rng);
  const auto b = convertGeometry(CubicBasis::Lagrange, g, CubicBasis::Bezier);
  const std::vector<Vec3> bv(b.begin(), b.end());
  for (int i = 0; i < 4; ++i) test::expectComponentsNear(deCasteljau(bv, i / 3.0), g[i], 1e-12);
}

TEST(BasisMatrices, BezierEndTangentsFromMatrix) {
  // s(t) = G M_B dT/dt with dT/dt = (0, 1, 2t, 3t^2) (lecture).
  std::mt19937 rng(24);
  const auto g = randomGeometry(rng);
  const Matrix4 mb = basisMatrix(CubicBasis::Bezier);
  const auto tangent = [&](double t) {
    const std::array<double, 4> dT{0.0, 1.0, 2.0 * t, 3.0 * t * t};
    const auto w = mb * dT;
    Vec3 s(0.0);
    for (int i = 0; i < 4; ++i) s += w[i] * g[i];
    return s;
  };
  test::expectComponentsNear(tangent(0.0), 3.0 * (g[1] - g[0]), 1e-14);
  test::expectComponentsNear(tangent(1.0), 3.0 * (g[3] - g[2]), 1e-14);
}

TEST(BasisMatrices, HermiteToBezierIsThirds) {
  // Geometry (p0, p3, s0, s3) -> Bezier (p0, p0 + s0/3, p3 - s3/3, p3).
  std::mt19937 rng(25);
  const auto g = randomGeometry(rng);
  const auto b = convertGeometry(CubicBasis::Hermite, g, CubicBasis::Bezier);
  test::expectComponentsNear(b[0], g[0], 1e-14);
  test::expectComponentsNear(b[1], g[0] + g[2] / 3.0, 1e-14);
  test::expectComponentsNear(b[2], g[1] - g[3] / 3.0, 1e-14);
  test::expectComponentsNear(b[3], g[1], 1e-14);
}

TEST(BasisMatrices, MatrixProductAndInverse) {
  std::mt19937 rng(26);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  Matrix4 a;
  for (auto& row : a.m)
    for (double& x : row) x = d(rng);
  const Matrix4 p = a * inverse(a);
  const Matrix4 q = inverse(a) * a;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      EXPECT_NEAR(p.m[i][j], i == j ? 1.0 : 0.0, 1e-12);
      EXPECT_NEAR(q.m[i][j], i == j ? 1.0 : 0.0, 1e-12);
    }
  Matrix4 singular;  // all zeros
  EXPECT_THROW(inverse(singular), std::logic_error);
}

}  // namespace
}  // namespace ct
