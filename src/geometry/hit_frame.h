#pragma once
// INTERNAL to src/geometry: small vector helpers shared by the hit reconstruction
// of static and moving geometry.

#include "curves/types.h"
#include "geometry/ray.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace ct::hitframe {

/// v / |v|, or fallback for a zero or non-finite v.
inline Vec3 safeNormalize(const Vec3& v, const Vec3& fallback) {
  const double l = glm::length(v);
  // One division, not three: the hits' normalisations wait on their divisions.
  return l > 0.0 && std::isfinite(l) ? v * (1.0 / l) : fallback;
}

/// Any unit vector perpendicular to unit n.
inline Vec3 anyPerpendicular(const Vec3& n) {
  const Vec3 a = std::abs(n.x) < 0.6 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  return glm::normalize(a - glm::dot(a, n) * n);
}

/// Unit v with its component along unit t removed (fallback when v is parallel to t).
inline Vec3 perpendicularPart(const Vec3& v, const Vec3& t, const Vec3& fallback) {
  return safeNormalize(v - glm::dot(v, t) * t, fallback);
}

/// Across-width coordinate of radial direction R seen along ray direction d on an axis
/// with tangent T: R . normalize(T x d) (+1 / -1 at the silhouettes, 0 facing the ray).
inline double acrossOf(const Vec3& radial, const Vec3& tangent, const Vec3& d) {
  const Vec3 b = glm::cross(tangent, d);
  const double l = glm::length(b);
  return l > 0.0 ? std::clamp(glm::dot(radial, b) / l, -1.0, 1.0) : 0.0;
}

inline Vec3f toF(const Vec3& v) {
  return Vec3f(static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z));
}

inline void setFrame(SurfaceHit& hit, const Vec3& position, const Vec3& ng, const Vec3& ns,
                     const Vec3& tangent) {
  hit.position = toF(position);
  hit.geometricNormal = toF(ng);
  hit.shadingNormal = toF(ns);
  hit.tangent = toF(tangent);
}

}  // namespace ct::hitframe
