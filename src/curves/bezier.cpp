#include "curves/bezier.h"

#include "curves/check.h"

#include <array>
#include <cmath>

namespace ct {

namespace {

/// Scratch space for de Casteljau: on the stack for the usual small degrees,
/// on the heap otherwise, so that evaluation of cubics never allocates.
class Scratch {
 public:
  explicit Scratch(std::span<const Vec3> points) : m_size(points.size()) {
    if (m_size > m_small.size()) m_large.resize(m_size);
    Vec3* d = data();
    for (std::size_t i = 0; i < m_size; ++i) d[i] = points[i];
  }
  Vec3* data() { return m_size > m_small.size() ? m_large.data() : m_small.data(); }

 private:
  std::size_t m_size;
  std::array<Vec3, 16> m_small;
  std::vector<Vec3> m_large;
};

/// One de Casteljau level in place: q_i <- (1-u) q_i + u q_{i+1}, i < count - 1.
void casteljauStep(Vec3* q, std::size_t count, double u) {
  const double v = 1.0 - u;
  for (std::size_t i = 0; i + 1 < count; ++i) q[i] = v * q[i] + u * q[i + 1];
}

}  // namespace

double bernstein(int n, int i, double u) {
  if (n < 0 || i < 0 || i > n) return 0.0;
  // Binomial(n, i) built multiplicatively; exact in double for all degrees used here.
  double binom = 1.0;
  const int k = i < n - i ? i : n - i;
  for (int j = 1; j <= k; ++j) binom = binom * (n - k + j) / j;
  return binom * std::pow(1.0 - u, n - i) * std::pow(u, i);
}

Vec3 deCasteljau(const std::vector<Vec3>& points, double u) {
  CT_CHECK(!points.empty());
  Scratch s(points);
  Vec3* q = s.data();
  for (std::size_t count = points.size(); count > 1; --count) casteljauStep(q, count, u);
  return q[0];
}

std::pair<std::vector<Vec3>, std::vector<Vec3>> subdivideBezier(const std::vector<Vec3>& points,
                                                                double u) {
  CT_CHECK(!points.empty());
  const std::size_t n1 = points.size();
  std::vector<Vec3> q = points;
  std::vector<Vec3> left(n1), right(n1);
  // The left half's control points are the first entries of each de Casteljau
  // level, the right half's the last entries (read in reverse level order).
  for (std::size_t level = 0; level < n1; ++level) {
    const std::size_t count = n1 - level;
    left[level] = q[0];
    right[count - 1] = q[count - 1];
    casteljauStep(q.data(), count, u);
  }
  return {std::move(left), std::move(right)};
}

std::vector<Vec3> elevateBezier(const std::vector<Vec3>& points) {
  CT_CHECK(!points.empty());
  // b'_i = (i / (n+1)) b_{i-1} + (1 - i / (n+1)) b_i,  i = 0..n+1.
  const std::size_t n = points.size() - 1;
  std::vector<Vec3> out(n + 2);
  out[0] = points[0];
  out[n + 1] = points[n];
  for (std::size_t i = 1; i <= n; ++i) {
    const double a = static_cast<double>(i) / static_cast<double>(n + 1);
    out[i] = a * points[i - 1] + (1.0 - a) * points[i];
  }
  return out;
}

std::vector<Vec3> bezierHodograph(const std::vector<Vec3>& points) {
  CT_CHECK(!points.empty());
  // A constant curve has the zero curve (one zero point) as derivative.
  if (points.size() == 1) return {Vec3(0.0)};
  const std::size_t n = points.size() - 1;
  std::vector<Vec3> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<double>(n) * (points[i + 1] - points[i]);
  return out;
}

Aabb bezierHullBounds(const std::vector<Vec3>& points) {
  Aabb box;
  for (const Vec3& p : points) box.extend(p);
  return box;
}

CurveDerivs evaluateBezier(std::span<const Vec3> points, double u) {
  CT_CHECK(!points.empty());
  // After n - k de Casteljau steps the k + 1 remaining points q_0..q_k are the
  // Bezier points of the osculating degree-k piece at u, and
  // d^k p / du^k = n! / (n-k)! * Delta^k q_0 (forward differences).
  const std::size_t n1 = points.size();
  const double n = static_cast<double>(n1 - 1);
  Scratch s(points);
  Vec3* q = s.data();
  CurveDerivs r;
  for (std::size_t count = n1; count >= 1; --count) {
    switch (count) {
      case 4:
        r.d3 = n * (n - 1.0) * (n - 2.0) * (q[3] - 3.0 * q[2] + 3.0 * q[1] - q[0]);
        break;
      case 3:
        r.d2 = n * (n - 1.0) * (q[2] - 2.0 * q[1] + q[0]);
        break;
      case 2:
        r.d1 = n * (q[1] - q[0]);
        break;
      case 1:
        r.p = q[0];
        return r;
      default:
        break;
    }
    casteljauStep(q, count, u);
  }
  return r;
}

}  // namespace ct
