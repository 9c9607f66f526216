// Hit reconstruction and secondary-ray spawning for EmbreeTraceableScene.
// Embree's hit (t, u, Ng) is turned into exact surface data in double precision:
// for round curves Embree reports v = 0 and only an approximate u, so the axis
// point is found again by projecting the hit onto the drawn segment, and the
// normal, the across-width coordinate and the surface point follow from it.

#include "geometry/embree_scene.h"

#include "curves/check.h"
#include "geometry/hit_frame.h"
#include "geometry/ray_offset.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ct {

using namespace hitframe;

namespace {

RTCRayHit toEmbree(const Ray& ray) {
  RTCRayHit rh{};
  rh.ray.org_x = ray.origin.x;
  rh.ray.org_y = ray.origin.y;
  rh.ray.org_z = ray.origin.z;
  rh.ray.tnear = ray.tnear;
  rh.ray.dir_x = ray.direction.x;
  rh.ray.dir_y = ray.direction.y;
  rh.ray.dir_z = ray.direction.z;
  rh.ray.time = ray.time;
  rh.ray.tfar = ray.tfar;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

}  // namespace

bool EmbreeTraceableScene::intersect(const Ray& ray, SurfaceHit& hit) const {
  RTCRayHit rh = toEmbree(ray);
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcIntersect1(m_scene.get(), &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  fillHit(ray, rh, hit);
  return true;
}

void EmbreeTraceableScene::intersectCoherent(const Ray* rays, int n, SurfaceHit* hits, bool* found) const {
  // Embree's packet traversal shares the node tests of neighbouring rays. The hits are
  // those of rtcIntersect1 up to the last bits of t and u: the packet kernels round
  // differently (EmbreeScene.CoherentBatchesFindTheHitsOfSingleRays). Measured with
  // strand_bench, primary rays: +3 % at 10^4 strands, +1 % at 10^5.
  constexpr int kLanes = 16;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  for (int base = 0; base < n; base += kLanes) {
    const int m = std::min(kLanes, n - base);
    alignas(64) int valid[kLanes];
    alignas(64) RTCRayHit16 packet;
    for (int k = 0; k < kLanes; ++k) {
      valid[k] = k < m ? -1 : 0;
      const RTCRayHit one = toEmbree(rays[base + std::min(k, m - 1)]);
      packet.ray.org_x[k] = one.ray.org_x;
      packet.ray.org_y[k] = one.ray.org_y;
      packet.ray.org_z[k] = one.ray.org_z;
      packet.ray.tnear[k] = one.ray.tnear;
      packet.ray.dir_x[k] = one.ray.dir_x;
      packet.ray.dir_y[k] = one.ray.dir_y;
      packet.ray.dir_z[k] = one.ray.dir_z;
      packet.ray.time[k] = one.ray.time;
      packet.ray.tfar[k] = one.ray.tfar;
      packet.ray.mask[k] = one.ray.mask;
      packet.ray.id[k] = static_cast<unsigned>(k);
      packet.ray.flags[k] = one.ray.flags;
      packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.primID[k] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, m_scene.get(), &ctx, &packet);
    for (int k = 0; k < m; ++k) {
      const int i = base + k;
      found[i] = packet.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
      if (!found[i]) continue;
      RTCRayHit one = toEmbree(rays[i]);
      one.ray.tfar = packet.ray.tfar[k];
      one.hit.Ng_x = packet.hit.Ng_x[k];
      one.hit.Ng_y = packet.hit.Ng_y[k];
      one.hit.Ng_z = packet.hit.Ng_z[k];
      one.hit.u = packet.hit.u[k];
      one.hit.v = packet.hit.v[k];
      one.hit.primID = packet.hit.primID[k];
      one.hit.geomID = packet.hit.geomID[k];
      one.hit.instID[0] = packet.hit.instID[0][k];
      fillHit(rays[i], one, hits[i]);
    }
  }
}

bool EmbreeTraceableScene::occluded(const Ray& ray) const {
  RTCRayHit rh = toEmbree(ray);
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcOccluded1(m_scene.get(), &ctx, &rh.ray);
  return rh.ray.tfar == -std::numeric_limits<float>::infinity();
}

void EmbreeTraceableScene::fillHit(const Ray& ray, const RTCRayHit& rh, SurfaceHit& hit) const {
  hit = SurfaceHit{};
  hit.distance = rh.ray.tfar;
  hit.geomID = rh.hit.geomID;
  hit.primID = rh.hit.primID;
  hit.time = ray.time;
  if (rh.hit.instID[0] != RTC_INVALID_GEOMETRY_ID) {  // shared motion (embree_instances.cpp)
    fillInstanceHit(ray, rh, hit);
    return;
  }
  const Vec3 o(ray.origin), d(ray.direction);
  const Vec3 x = o + static_cast<double>(rh.ray.tfar) * d;
  const Vec3 dn = safeNormalize(d, Vec3(0, 0, 1));
  const Vec3 ngEmbree = safeNormalize(Vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z), -dn);
  const GeomInfo& g = m_geoms[rh.hit.geomID];
  const std::uint32_t prim = rh.hit.primID;
  if (g.part >= 0) {  // moving geometry: reconstructed at the ray's time (embree_motion.cpp)
    fillMovingHit(ray, rh, x, dn, ngEmbree, hit);
    return;
  }

  switch (g.kind) {
    case GeomKind::Curve:  // every curve with a geometry of its own moves: handled above
    case GeomKind::Instance:  // hits report the instanced geometry: handled above
      CT_CHECK(false && "static curves are drawn in groups");
      return;
    case GeomKind::CurveGroup: {
      const CurveGroup& group = m_groups[g.index];
      fillCurveHit(group.drawn, group.curveOf[prim], prim, rh.hit.u, x, dn, ngEmbree, hit);
      return;
    }
    case GeomKind::CurveChords: {
      // Chord j of n of its piece covers the piece's u in [j / n, (j + 1) / n].
      const CurveGroup& group = m_groups[g.index];
      std::uint32_t piece = group.chordPiece[prim];
      const std::uint32_t first = group.chordFirst[piece], n = group.chordFirst[piece + 1] - first;
      double u = (static_cast<double>(prim - first) + std::clamp(static_cast<double>(rh.hit.u), 0.0, 1.0)) / n;
      // A chord leans against the curve, so a point on its tube next to a joint of two
      // pieces may have its foot on the neighbouring piece: look there when the foot on
      // this one is its end (at a kink it is the end of both).
      ProjectedPiece projected{segmentBezier(group.drawn, piece), {}};
      projected.foot = footOnBezier(projected.bz, x, u);
      u = projected.foot.u;
      const bool joinedNext = u >= 1.0 && (group.chordFlags[group.chordFirst[piece + 1] - 1] & kNeighborRight);
      const bool joinedPrev = u <= 0.0 && (group.chordFlags[first] & kNeighborLeft);
      if (joinedNext || joinedPrev) {
        const std::uint32_t other = joinedNext ? piece + 1 : piece - 1;
        ProjectedPiece there{segmentBezier(group.drawn, other), {}};
        there.foot = footOnBezier(there.bz, x, joinedNext ? 0.0 : 1.0);
        if (there.foot.u > 0.0 && there.foot.u < 1.0) {
          piece = other;
          projected = there;
        }
      }
      fillCurveHit(group.drawn, group.curveOf[piece], piece, projected.foot.u, x, dn, ngEmbree, hit, &projected);
      return;
    }
    case GeomKind::AuxSpheres:
      fillAuxSphereHit(m_aux, prim, x, dn, ngEmbree, hit);
      return;
    case GeomKind::OverlayLines:
    case GeomKind::OverlayCones: {
      const LineSet& set = g.kind == GeomKind::OverlayLines ? m_lines : m_cones;
      const glm::vec4 a = set.vertices[set.indices[prim]], b = set.vertices[set.indices[prim] + 1];
      fillLineHit(set.records[prim], Vec3(a), Vec3(b), a.w, b.w, rh.hit.u, x, dn, ngEmbree, hit);
      return;
    }
    case GeomKind::ObjectSpheres: {
      const glm::vec4 s = m_sphereVertices[prim];
      const Vec3 c(s);
      const Vec3 n = safeNormalize(x - c, ngEmbree);
      const Vec3 tangent = perpendicularPart(glm::cross(Vec3(0, 1, 0), n), n, anyPerpendicular(n));
      setFrame(hit, c + static_cast<double>(s.w) * n, n, n, tangent);
      hit.kind = SurfaceHit::Kind::Object;
      hit.objectIndex = m_spherePrims[prim].objectIndex;
      hit.material = m_spherePrims[prim].material;
      hit.radius = s.w;
      return;
    }
    case GeomKind::Quads: {
      const auto& q = m_quadIndices[prim];
      const Vec3 p0(m_quadVertices[q[0]]), p1(m_quadVertices[q[1]]), p3(m_quadVertices[q[3]]);
      const Vec3 e1 = p1 - p0, e2 = p3 - p0;
      Vec3 n = safeNormalize(glm::cross(e1, e2), ngEmbree);
      if (glm::dot(n, dn) > 0.0) n = -n;  // two-sided: face the incoming ray
      const Vec3 onPlane = x - glm::dot(x - p0, n) * n;
      setFrame(hit, onPlane, n, n, safeNormalize(e1, anyPerpendicular(n)));
      hit.kind = SurfaceHit::Kind::Object;
      hit.objectIndex = m_quadPrims[prim].objectIndex;
      hit.material = m_quadPrims[prim].material;
      return;
    }
    case GeomKind::Mesh: {
      const MeshData& mesh = m_meshes[g.index];
      const auto& tri = mesh.triangles[prim];
      const Vec3 p0(mesh.vertices[tri[0]]), p1(mesh.vertices[tri[1]]), p2(mesh.vertices[tri[2]]);
      const double u = rh.hit.u, v = rh.hit.v;
      Vec3 n = safeNormalize(glm::cross(p1 - p0, p2 - p0), ngEmbree);
      if (glm::dot(n, dn) > 0.0) n = -n;
      setFrame(hit, (1.0 - u - v) * p0 + u * p1 + v * p2, n, n, safeNormalize(p1 - p0, anyPerpendicular(n)));
      hit.kind = SurfaceHit::Kind::Object;
      hit.objectIndex = mesh.prim.objectIndex;
      hit.material = mesh.prim.material;
      return;
    }
  }
}

void EmbreeTraceableScene::fillAuxSphereHit(const AuxSphereSet& set, std::uint32_t k, const Vec3& x,
                                            const Vec3& d, const Vec3& ng, SurfaceHit& hit) {
  const AuxSphere& s = set.records[k];
  const glm::vec4 v = set.vertices[k];
  const Vec3 center(v);
  const double radius = v.w;
  const Vec3 n = safeNormalize(x - center, ng);
  const Vec3 axis(s.tangent);
  const Vec3 tangent = axis == Vec3(0.0) ? anyPerpendicular(n) : perpendicularPart(axis, n, anyPerpendicular(n));
  setFrame(hit, center + radius * n, n, n, tangent);
  hit.kind = s.overlay ? SurfaceHit::Kind::Overlay : SurfaceHit::Kind::Curve;
  hit.curveIndex = s.curveIndex;
  hit.curveParam = s.param;
  hit.material = s.material;
  hit.radius = v.w;
  // Caps continue the tube's across coordinate over the rim.
  if (!s.overlay && axis != Vec3(0.0)) hit.across = static_cast<float>(acrossOf(n, axis, d));
}

void EmbreeTraceableScene::fillLineHit(const LineRecord& rec, const Vec3& pa, const Vec3& pb, double ra,
                                       double rb, double uEmbree, const Vec3& x, const Vec3& d,
                                       const Vec3& ng, SurfaceHit& hit) {
  const Vec3 axis = safeNormalize(pb - pa, anyPerpendicular(ng));
  const double u = std::clamp(uEmbree, 0.0, 1.0);
  // Embree's cone and cone-sphere normals are exact and outward.
  setFrame(hit, x, ng, ng, axis);
  hit.kind = SurfaceHit::Kind::Overlay;
  hit.curveIndex = rec.curveIndex;
  hit.curveParam = rec.t0 + u * (rec.t1 - rec.t0);
  hit.material = rec.material;
  hit.radius = static_cast<float>(ra + u * (rb - ra));
  const Vec3 radial = perpendicularPart(x - (pa + u * (pb - pa)), axis, ng);
  hit.across = static_cast<float>(acrossOf(radial, axis, d));
}

void EmbreeTraceableScene::fillCurveHit(const CurveBuffers& b, std::uint32_t curve, std::uint32_t prim,
                                        double uEmbree, const Vec3& x, const Vec3& d, const Vec3& ng,
                                        SurfaceHit& hit, const ProjectedPiece* chordPiece) const {
  // One basis change for the projection and the evaluation (this runs once per curve hit).
  // Chord hits come projected already, with their piece (the CurveChords case of fillHit).
  const bool chord = chordPiece != nullptr;
  ProjectedPiece own;
  const ProjectedPiece* piece = chordPiece;
  if (!chord) {
    own.bz = segmentBezier(b, prim);
    own.foot = footOnBezier(own.bz, x, uEmbree);
    piece = &own;
  }
  const std::array<glm::dvec4, 4>& bz = piece->bz;
  const double u = piece->foot.u;
  const SegmentPoint& sp = piece->foot.point;
  const double speed1 = glm::length(sp.d1);
  const Vec3 tangent = speed1 > 0.0 && std::isfinite(speed1) ? sp.d1 * (1.0 / speed1) : anyPerpendicular(ng);
  const Vec3 radial = perpendicularPart(x - sp.p, tangent, ng);
  hit.kind = SurfaceHit::Kind::Curve;
  hit.curveIndex = curve;
  hit.curveParam = b.segmentRange[prim].at(u);
  hit.material = m_curveInfo[curve].material;
  hit.radius = static_cast<float>(sp.r);

  switch (b.style) {
    case CurveStyle::Round:
    case CurveStyle::Cone: {
      if (chord) {
        // The surface Embree tested is the chord tube: rays start from it, along its
        // exact outward normal. Shading follows the exact tube, which may lie inside the
        // chord tube by up to the chords' deviation, so rays placed on it (hair exits)
        // start that much further out. Past the end of the piece (on the sphere that
        // closes a chain or fills a kink) the exact surface is that sphere, as the caps
        // of exact tubes are.
        const Vec3 rel = x - sp.p;
        const double along = glm::dot(rel, tangent);
        Vec3 n;
        if ((u <= 0.0 && along < 0.0) || (u >= 1.0 && along > 0.0)) {
          n = safeNormalize(rel, ng);
        } else {
          const double slope = speed1 > 0.0 ? sp.dr / speed1 : 0.0;
          n = safeNormalize(radial - slope * tangent, ng);
        }
        setFrame(hit, x, ng, n, tangent);
        hit.across = static_cast<float>(acrossOf(radial, tangent, d));
        hit.surfaceSlack = static_cast<float>(2.0 * m_chordRule.tolerance * largestControlRadius(bz));
        return;
      }
      if (b.basis == CurveBasis::Linear) {
        // Cones (and the joint spheres of round linear curves) are intersected in
        // closed form; Embree's outward normal is exact there.
        setFrame(hit, x, ng, ng, tangent);
        hit.across = static_cast<float>(acrossOf(radial, tangent, d));
        return;
      }
      // Swept circle: the surface point is p(u) + r(u) R in the plane normal to the
      // tangent; its normal tilts against the tangent by the radius slope,
      // n ~ R - (dr/ds) T with dr/ds = r'(u) / |p'(u)| (a cone's normal).
      const double slope = speed1 > 0.0 ? sp.dr / speed1 : 0.0;
      const Vec3 n = safeNormalize(radial - slope * tangent, ng);
      setFrame(hit, sp.p + sp.r * radial, n, n, tangent);
      hit.across = static_cast<float>(acrossOf(radial, tangent, d));
      return;
    }
    case CurveStyle::Flat: {
      // Ray-facing ribbon: its plane contains the axis and B = T x d; the shading
      // normal is that of the tube the ribbon stands for, h B + sqrt(1 - h^2) N.
      const Vec3 facing = perpendicularPart(-d, tangent, -d);
      const Vec3 across = safeNormalize(glm::cross(tangent, d), anyPerpendicular(tangent));
      const double h = sp.r > 0.0 ? std::clamp(glm::dot(x - sp.p, across) / sp.r, -1.0, 1.0) : 0.0;
      const Vec3 shading = safeNormalize(h * across + std::sqrt(std::max(0.0, 1.0 - h * h)) * facing, facing);
      setFrame(hit, x, facing, shading, tangent);
      hit.across = static_cast<float>(h);
      return;
    }
    case CurveStyle::NormalOriented: {
      Vec3 n = ng;
      if (glm::dot(n, d) > 0.0) n = -n;  // two-sided: face the incoming ray
      Vec3 shading = perpendicularPart(segmentNormal(b, prim, u), tangent, n);
      if (glm::dot(shading, n) < 0.0) shading = -shading;
      const Vec3 width = safeNormalize(glm::cross(tangent, shading), anyPerpendicular(tangent));
      setFrame(hit, x, n, shading, tangent);
      hit.across = sp.r > 0.0 ? static_cast<float>(std::clamp(glm::dot(x - sp.p, width) / sp.r, -1.0, 1.0)) : 0.0f;
      return;
    }
  }
}

Ray EmbreeTraceableScene::spawnRay(const SurfaceHit& from, const Vec3f& dir, float tfar) const {
  Ray r;
  r.direction = dir;
  r.tnear = 0.0f;  // the origin offset alone keeps the ray off its surface (ray_offset.h)
  r.tfar = tfar;
  r.time = from.time;
  r.origin = offsetAlongNormal(from.position, from.geometricNormal, dir,
                               surfaceOffset(from.position, from.radius, m_sceneScale) + from.surfaceSlack);
  return r;
}

Ray EmbreeTraceableScene::spawnRayTo(const SurfaceHit& from, const Vec3f& to) const {
  Ray r = spawnRay(from, to - from.position, 1.0f);
  r.direction = to - r.origin;
  r.tfar = tfarShortOf(r.origin, to, m_sceneScale);
  return r;
}

}  // namespace ct
