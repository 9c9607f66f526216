#include "geometry/ray_offset.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace ct {

namespace {

float maxAbs(const Vec3f& p) { return std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}); }

}  // namespace

float surfaceOffset(const Vec3f& p, float radius, float sceneScale) {
  return kOffsetRelative * (maxAbs(p) + 1e-3f * sceneScale) + kOffsetRadiusFraction * radius;
}

Vec3f offsetAlongNormal(const Vec3f& p, const Vec3f& n, const Vec3f& dir, float eps) {
  return glm::dot(dir, n) >= 0.0f ? p + eps * n : p - eps * n;
}

float tfarShortOf(const Vec3f& origin, const Vec3f& to, float sceneScale) {
  const float len = glm::length(to - origin);
  if (!(len > 0.0f)) return 0.0f;
  // Twice the surface offset at the target, and never less than 1e-5 of the length.
  const float shortBy = std::max(2.0f * surfaceOffset(to, 0.0f, sceneScale), 1e-5f * len);
  return std::max(0.0f, 1.0f - shortBy / len);
}

}  // namespace ct
