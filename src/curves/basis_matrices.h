#pragma once
// The lecture's geometry x basis form p(t) = G M T(t) for cubics, with
// T(t) = (1, t, t^2, t^3)^T and G = (g0 g1 g2 g3) the geometry matrix.

#include "curves/curve.h"

#include <array>

namespace ct {

/// A 4x4 matrix stored row-major, m[row][col], written as in the lecture.
struct Matrix4 {
  std::array<std::array<double, 4>, 4> m{};
  static Matrix4 identity();
  Matrix4 operator*(const Matrix4& o) const;
  std::array<double, 4> operator*(const std::array<double, 4>& v) const;
};

/// Inverse by Gauss-Jordan with partial pivoting; CT_CHECKs on a singular matrix.
Matrix4 inverse(const Matrix4& a);

/// M_L (Lagrange at t = 0, 1/3, 2/3, 1), M_B, M_H (geometry p0, p3, s0, s3),
/// uniform cubic B-spline and Catmull-Rom (geometry p0..p3, segment p1 -> p2).
Matrix4 basisMatrix(CubicBasis basis);

/// T(t) = (1, t, t^2, t^3).
std::array<double, 4> monomials(double t);

/// Blending functions b_i(t) = (M T(t))_i of a basis.
std::array<double, 4> blendingFunctions(CubicBasis basis, double t);

/// p(t) = G M T(t) for a geometry in the given basis.
Vec3 evaluateCubic(CubicBasis basis, const std::array<Vec3, 4>& geometry, double t);

/// The geometry describing the same cubic in another basis: G_to = G_from M_from M_to^-1.
std::array<Vec3, 4> convertGeometry(CubicBasis from, const std::array<Vec3, 4>& geometry,
                                    CubicBasis to);

}  // namespace ct
