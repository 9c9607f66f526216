#pragma once
// Small value types shared by the curve library.

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include <limits>

namespace ct {

using Vec3 = glm::dvec3;

/// A closed parameter interval [lo, hi].
struct Interval {
  double lo = 0.0;
  double hi = 1.0;
  double length() const { return hi - lo; }
  bool contains(double t) const { return t >= lo && t <= hi; }
};

/// Axis-aligned bounding box; empty until the first point is added.
struct Aabb {
  Vec3 lo{std::numeric_limits<double>::infinity()};
  Vec3 hi{-std::numeric_limits<double>::infinity()};

  bool empty() const { return lo.x > hi.x; }
  void extend(const Vec3& p);
  void extend(const Aabb& b);
  Vec3 diagonal() const { return empty() ? Vec3(0.0) : hi - lo; }
  bool contains(const Vec3& p, double eps = 0.0) const;
};

/// An affine map x -> linear * x + offset, applied to control points.
struct Affine {
  glm::dmat3 linear{1.0};
  Vec3 offset{0.0};

  Vec3 applyPoint(const Vec3& p) const { return linear * p + offset; }
  /// Tangents and other difference vectors ignore the translation.
  Vec3 applyVector(const Vec3& v) const { return linear * v; }
};

}  // namespace ct
