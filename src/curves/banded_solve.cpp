#include "curves/banded_solve.h"

#include "curves/check.h"

#include <cstddef>

namespace ct {
namespace {

// Thomas algorithm (Gaussian elimination without pivoting on a tridiagonal
// matrix), for any right-hand-side type that is a vector space over double.
// Stable for the diagonally dominant systems the splines produce.
template <typename T>
std::vector<T> thomas(const std::vector<double>& sub, std::vector<double> diag,
                      std::vector<double> sup, std::vector<T> rhs) {
  const std::size_t n = diag.size();
  if (n == 0) return rhs;
  CT_CHECK(diag[0] != 0.0);
  // Forward sweep: row i becomes x[i] + sup'[i] x[i+1] = rhs'[i].
  sup[0] /= diag[0];
  rhs[0] /= diag[0];
  for (std::size_t i = 1; i < n; ++i) {
    const double pivot = diag[i] - sub[i] * sup[i - 1];
    CT_CHECK(pivot != 0.0);
    if (i + 1 < n) sup[i] /= pivot;
    rhs[i] = (rhs[i] - sub[i] * rhs[i - 1]) / pivot;
  }
  // Back substitution.
  for (std::size_t i = n - 1; i-- > 0;) rhs[i] -= sup[i] * rhs[i + 1];
  return rhs;
}

}  // namespace

std::vector<Vec3> solveTridiagonal(std::vector<double> sub, std::vector<double> diag,
                                   std::vector<double> sup, std::vector<Vec3> rhs) {
  const std::size_t n = diag.size();
  CT_CHECK(sub.size() == n && sup.size() == n && rhs.size() == n);
  return thomas(sub, std::move(diag), std::move(sup), std::move(rhs));
}

std::vector<Vec3> solveCyclicTridiagonal(std::vector<double> sub, std::vector<double> diag,
                                         std::vector<double> sup, std::vector<Vec3> rhs) {
  const std::size_t n = diag.size();
  CT_CHECK(sub.size() == n && sup.size() == n && rhs.size() == n);
  if (n == 0) return rhs;
  if (n == 1) {
    // x[0] couples to itself through both corners.
    const double a = diag[0] + sub[0] + sup[0];
    CT_CHECK(a != 0.0);
    return {rhs[0] / a};
  }
  if (n == 2) {
    // Both off-diagonal couplings of a row land on the same neighbour: Cramer's rule.
    const double a = diag[0], b = sub[0] + sup[0], c = sub[1] + sup[1], d = diag[1];
    const double det = a * d - b * c;
    CT_CHECK(det != 0.0);
    return {(d * rhs[0] - b * rhs[1]) / det, (a * rhs[1] - c * rhs[0]) / det};
  }
  // Sherman-Morrison: A = T + u v^T with the corners moved into a rank-one term,
  // u = (gamma, 0, ..., 0, alpha), v = (1, 0, ..., 0, beta / gamma), where
  // beta = A[0][n-1] = sub[0] and alpha = A[n-1][0] = sup[n-1]. gamma = -diag[0]
  // keeps T's first pivot away from cancellation. Then
  // x = y - (v.y / (1 + v.z)) z with T y = rhs, T z = u.
  const double beta = sub[0];
  const double alpha = sup[n - 1];
  const double gamma = -diag[0];
  CT_CHECK(gamma != 0.0);
  diag[0] -= gamma;
  diag[n - 1] -= alpha * beta / gamma;
  sub[0] = 0.0;
  sup[n - 1] = 0.0;

  std::vector<double> u(n, 0.0);
  u[0] = gamma;
  u[n - 1] = alpha;
  const std::vector<Vec3> y = thomas(sub, diag, sup, std::move(rhs));
  const std::vector<double> z = thomas(sub, std::move(diag), std::move(sup), std::move(u));

  const double vz = z[0] + beta / gamma * z[n - 1];
  const Vec3 vy = y[0] + beta / gamma * y[n - 1];
  const double denom = 1.0 + vz;
  CT_CHECK(denom != 0.0);
  const Vec3 factor = vy / denom;
  std::vector<Vec3> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = y[i] - factor * z[i];
  return x;
}

}  // namespace ct
