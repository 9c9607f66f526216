#pragma once
// Small helpers shared by the spline, B-spline and Catmull-Rom constructions
// for validating user input and writing precise error messages.

#include "curves/check.h"
#include "curves/types.h"

#include <charconv>
#include <cmath>
#include <string>
#include <vector>

namespace ct {

/// Shortest text that reads back as exactly x ("0.2", not "0.200000").
inline std::string numberText(double x) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

/// "(x, y, z)" with numberText coordinates.
inline std::string pointText(const Vec3& p) {
  // Appended piecewise: `"(" + std::string` trips GCC 12's false -Wrestrict (PR 105329).
  std::string s(1, '(');
  s += numberText(p.x);
  s += ", ";
  s += numberText(p.y);
  s += ", ";
  s += numberText(p.z);
  s += ')';
  return s;
}

/// True when all three coordinates are finite.
inline bool isFinitePoint(const Vec3& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

/// Throws CurveError("points/i", ...) for the first point with a non-finite coordinate.
inline void requireFinitePoints(const std::vector<Vec3>& points) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!isFinitePoint(points[i])) {
      throw CurveError("points/" + std::to_string(i),
                       "point " + std::to_string(i) + " is not finite: " + pointText(points[i]));
    }
  }
}

}  // namespace ct
