#include "curves/parameterization.h"

#include "curves/check.h"
#include "curves/construction_input.h"

#include <glm/geometric.hpp>

#include <cmath>
#include <string>

namespace ct {

std::vector<double> parameterize(const std::vector<Vec3>& points, Parameterization kind) {
  switch (kind) {
    case Parameterization::Uniform:
      return parameterizeAlpha(points, 0.0);
    case Parameterization::Chordal:
      return parameterizeAlpha(points, 1.0);
    case Parameterization::Centripetal:
      return parameterizeAlpha(points, 0.5);
  }
  CT_CHECK(false);
  return {};
}

std::vector<double> parameterizeAlpha(const std::vector<Vec3>& points, double alpha) {
  if (points.size() < 2) {
    throw CurveError("points", "a parameterisation needs at least 2 points, got " +
                                   std::to_string(points.size()));
  }
  if (!std::isfinite(alpha) || alpha < 0.0) {
    throw CurveError("alpha", "the parameterisation exponent alpha must be finite and >= 0, got " +
                                  numberText(alpha));
  }
  requireFinitePoints(points);

  const std::size_t n = points.size() - 1;
  std::vector<double> t(n + 1, 0.0);
  // alpha == 0 is uniform, also for coincident points (pow(0, 0) would be 1 anyway,
  // but i / n is exact where a normalised cumulative sum may be off by an ulp).
  if (alpha > 0.0) {
    for (std::size_t i = 0; i < n; ++i) {
      t[i + 1] = t[i] + std::pow(glm::length(points[i + 1] - points[i]), alpha);
    }
  }
  const double total = t[n];
  if (alpha == 0.0 || !(total > 0.0) || !std::isfinite(total)) {
    // Uniform, or every point coincides: nothing to measure, so fall back to uniform.
    for (std::size_t i = 0; i <= n; ++i) t[i] = static_cast<double>(i) / static_cast<double>(n);
    return t;
  }
  // Coincident consecutive points give equal t_i (a zero step): no division by
  // a chord length happens, only by the positive total. Constructions that need
  // strictly increasing parameters reject such input through requireIncreasing.
  for (std::size_t i = 1; i < n; ++i) t[i] /= total;
  t[n] = 1.0;
  return t;
}

void requireIncreasing(const std::vector<double>& params) {
  for (std::size_t j = 0; j < params.size(); ++j) {
    const std::string input = "params/" + std::to_string(j);
    if (!std::isfinite(params[j])) {
      throw CurveError(
          input, "parameter t_" + std::to_string(j) + " is not finite: " + numberText(params[j]));
    }
    if (j > 0 && !(params[j] > params[j - 1])) {
      throw CurveError(input, "params must be strictly increasing: t_" + std::to_string(j) + " = " +
                                  numberText(params[j]) + " <= t_" + std::to_string(j - 1) + " = " +
                                  numberText(params[j - 1]));
    }
  }
}

}  // namespace ct
