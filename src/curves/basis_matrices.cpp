#include "curves/basis_matrices.h"

#include "curves/check.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace ct {

Matrix4 Matrix4::identity() {
  Matrix4 r;
  for (int i = 0; i < 4; ++i) r.m[i][i] = 1.0;
  return r;
}

Matrix4 Matrix4::operator*(const Matrix4& o) const {
  Matrix4 r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      double s = 0.0;
      for (int k = 0; k < 4; ++k) s += m[i][k] * o.m[k][j];
      r.m[i][j] = s;
    }
  return r;
}

std::array<double, 4> Matrix4::operator*(const std::array<double, 4>& v) const {
  std::array<double, 4> r{};
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) r[i] += m[i][k] * v[k];
  return r;
}

Matrix4 inverse(const Matrix4& a) {
  // Gauss-Jordan on [a | I] with partial pivoting.
  Matrix4 l = a;
  Matrix4 r = Matrix4::identity();
  double scale = 0.0;
  for (const auto& row : a.m)
    for (double x : row) scale = std::max(scale, std::abs(x));
  for (int col = 0; col < 4; ++col) {
    int pivot = col;
    for (int row = col + 1; row < 4; ++row)
      if (std::abs(l.m[row][col]) > std::abs(l.m[pivot][col])) pivot = row;
    CT_CHECK(std::abs(l.m[pivot][col]) > 1e-14 * scale);
    std::swap(l.m[pivot], l.m[col]);
    std::swap(r.m[pivot], r.m[col]);
    const double inv = 1.0 / l.m[col][col];
    for (int j = 0; j < 4; ++j) {
      l.m[col][j] *= inv;
      r.m[col][j] *= inv;
    }
    for (int row = 0; row < 4; ++row) {
      if (row == col) continue;
      const double f = l.m[row][col];
      if (f == 0.0) continue;
      for (int j = 0; j < 4; ++j) {
        l.m[row][j] -= f * l.m[col][j];
        r.m[row][j] -= f * r.m[col][j];
      }
    }
  }
  return r;
}

namespace {

Matrix4 fromRows(std::array<std::array<double, 4>, 4> rows, double factor = 1.0) {
  Matrix4 r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) r.m[i][j] = factor * rows[i][j];
  return r;
}

}  // namespace

Matrix4 basisMatrix(CubicBasis basis) {
  // Row i holds the monomial coefficients (1, t, t^2, t^3) of blending function b_i.
  switch (basis) {
    case CubicBasis::Lagrange:
      // M_L = A^-1 for t = 0, 1/3, 2/3, 1 (lecture, "Lagrange curve").
      return fromRows({{{1.0, -5.5, 9.0, -4.5},
                        {0.0, 9.0, -22.5, 13.5},
                        {0.0, -4.5, 18.0, -13.5},
                        {0.0, 1.0, -4.5, 4.5}}});
    case CubicBasis::Bezier:
      // Bernstein polynomials (1-t)^3, 3(1-t)^2 t, 3(1-t) t^2, t^3.
      return fromRows({{{1.0, -3.0, 3.0, -1.0},
                        {0.0, 3.0, -6.0, 3.0},
                        {0.0, 0.0, 3.0, -3.0},
                        {0.0, 0.0, 0.0, 1.0}}});
    case CubicBasis::Hermite:
      // Geometry (p0, p3, s0, s3): b = (1-3t^2+2t^3, 3t^2-2t^3, t-2t^2+t^3, -t^2+t^3).
      return fromRows({{{1.0, 0.0, -3.0, 2.0},
                        {0.0, 0.0, 3.0, -2.0},
                        {0.0, 1.0, -2.0, 1.0},
                        {0.0, 0.0, -1.0, 1.0}}});
    case CubicBasis::BSpline:
      // Uniform cubic B-spline segment: b_0 = (1-t)^3/6, ..., b_3 = t^3/6.
      return fromRows({{{1.0, -3.0, 3.0, -1.0},
                        {4.0, 0.0, -6.0, 3.0},
                        {1.0, 3.0, 3.0, -3.0},
                        {0.0, 0.0, 0.0, 1.0}}},
                      1.0 / 6.0);
    case CubicBasis::CatmullRom:
      // Uniform Catmull-Rom (tension 1/2): the Hermite segment p1 -> p2 with
      // tangents (p2 - p0)/2 and (p3 - p1)/2.
      return fromRows({{{0.0, -1.0, 2.0, -1.0},
                        {2.0, 0.0, -5.0, 3.0},
                        {0.0, 1.0, 4.0, -3.0},
                        {0.0, 0.0, -1.0, 1.0}}},
                      0.5);
  }
  CT_CHECK(false && "unknown cubic basis");
  return {};
}

std::array<double, 4> monomials(double t) { return {1.0, t, t * t, t * t * t}; }

std::array<double, 4> blendingFunctions(CubicBasis basis, double t) {
  return basisMatrix(basis) * monomials(t);
}

Vec3 evaluateCubic(CubicBasis basis, const std::array<Vec3, 4>& geometry, double t) {
  // G M T(t) = sum_i g_i b_i(t).
  const std::array<double, 4> b = blendingFunctions(basis, t);
  Vec3 p(0.0);
  for (int i = 0; i < 4; ++i) p += b[i] * geometry[i];
  return p;
}

std::array<Vec3, 4> convertGeometry(CubicBasis from, const std::array<Vec3, 4>& geometry,
                                    CubicBasis to) {
  // G_from M_from T = G_to M_to T for all t  <=>  G_to = G_from (M_from M_to^-1).
  const Matrix4 n = basisMatrix(from) * inverse(basisMatrix(to));
  std::array<Vec3, 4> out{};
  for (int k = 0; k < 4; ++k) {
    Vec3 g(0.0);
    for (int i = 0; i < 4; ++i) g += n.m[i][k] * geometry[i];
    out[k] = g;
  }
  return out;
}

}  // namespace ct
