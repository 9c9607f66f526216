#pragma once
// Starting secondary rays on a surface without acne (re-hitting the surface the
// ray leaves, through rounding) and without leaks (starting on the wrong side of
// it, or inside something else).
//
// The rule, for every primitive with a true normal (round tubes, caps, spheres,
// cones, ribbons, triangles, quads): recompute the hit point exactly on the
// analytic surface (in double: foot of the perpendicular on the curve axis plus
// r(u) times the radial direction; sphere centre plus R n; barycentric triangle
// point), then move it along the true geometric normal, to the side the new ray
// leaves into, by
//     eps = 2^-16 (max|p_i| + 1e-3 S) + 1e-3 r,
// with S the scene's coordinate scale and r the local tube radius (0 for flat
// surfaces). 2^-16 is 128 float ulps: Embree's round-curve intersector was
// measured to put the surface up to ~10 ulps of |p| (and ~1e-4 r) away from the
// exact one, so the moved origin is safely outside (or, for inward rays, inside)
// the surface as Embree sees it: no acne, and tnear stays 0. The offset is tiny
// against the tube (eps << r whenever r >> 2e-5 |p|, i.e. any tube wider than a
// few hundred ulps), so the origin cannot pass through the tube's far wall or into
// a neighbour that is not touching it: no leak. Only surfaces closer than eps to
// the hit point (touching contact) can be skipped.
//
// Round curves traced as chords (chords.h) have two surfaces: the chord tube Embree
// tests and the exact tube shading uses, at most the chords' deviation apart. A hit is
// placed on the chord tube with its exact normal, so the rule holds there; a point put
// on the exact tube (a hair fibre's exit) may be inside the chord tube, so spawnRay adds
// SurfaceHit::surfaceSlack, twice the deviation bound, to the offset of chord hits.
//
// Ray-facing flat curves have no fixed surface: the ribbon turns to face every
// ray. They are treated the same way, with the normal facing the incoming ray
// (the ribbon's plane for that ray). A new ray sees the ribbon turned towards
// it, in a plane through the axis; Embree's ribbon test does not report that
// ribbon next to the ray origin (measured: of 19,200 random rays started exactly
// on flat-curve hits, 3 met their ribbon again, all at more than 3 radii and in
// grazing directions; none with the offset within 2 radii). Moving the origin
// further, e.g. out to the tube the ribbon stands for, would shift it by up to a
// radius sideways and push rays from strands resting on a surface through it.

#include "geometry/ray.h"

namespace ct {

/// 2^-16: the relative size of the offset (128 float ulps).
inline constexpr float kOffsetRelative = 1.0f / 65536.0f;
/// Fraction of the tube radius added to the offset.
inline constexpr float kOffsetRadiusFraction = 1e-3f;

/// eps for leaving a surface at p with local radius r (0 for flat surfaces) in a
/// scene of coordinate scale sceneScale (largest absolute bounds coordinate).
float surfaceOffset(const Vec3f& p, float radius, float sceneScale);

/// p moved by eps along n, to the side of dir (dir . n >= 0: along n).
Vec3f offsetAlongNormal(const Vec3f& p, const Vec3f& n, const Vec3f& dir, float eps);

/// tfar for a ray from origin with direction (to - origin) that stops short of `to`
/// by the offset at `to` (so a surface at `to` is not reported).
float tfarShortOf(const Vec3f& origin, const Vec3f& to, float sceneScale);

}  // namespace ct
