// Motion blur for EmbreeTraceableScene. Curves and objects with a motion
// (SceneDesc: their coordinates are local to the moving frame) get Embree
// geometries of their own, with K time steps spread evenly over the frame's
// shutter interval (scene_time.h): step k holds the rest-pose buffers moved by
// the rigid pose at that time. Embree interpolates the step buffers linearly
// at the ray's time; since every pose is affine, that interpolation is itself
// the affine map lerp(pose_i, pose_i+1) of the rest pose (MovingPart::at), so
// hits are reconstructed from the rest buffers moved by that map, exactly the
// control points Embree intersected. K comes from chooseTimeSteps: the fewest
// steps (at most RTC_MAX_TIME_STEP_COUNT) whose interpolation stays within
// kMotionTolerance of the entity's half bounding-box diagonal of the true pose.

#include "geometry/embree_scene.h"

#include "curves/check.h"
#include "geometry/hit_frame.h"
#include "scene/scene_time.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace ct {

namespace {

using namespace hitframe;

/// Allowed deviation of the interpolated motion, as a fraction of the moving entity's size.
constexpr double kMotionTolerance = 0.01;

glm::vec4 movePoint(const Affine& a, const glm::vec4& v) {
  const Vec3 p = a.applyPoint(Vec3(v));
  return {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z), v.w};
}

glm::vec4 moveVector(const Affine& a, const glm::vec4& v) {
  const Vec3 p = a.applyVector(Vec3(v));
  return {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z), v.w};
}

std::vector<glm::vec4> moveAll(const Affine& a, const std::vector<glm::vec4>& v, bool points) {
  std::vector<glm::vec4> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    out[i] = points ? movePoint(a, v[i]) : moveVector(a, v[i]);
  return out;
}

}  // namespace

void EmbreeTraceableScene::moveAuxSpheresOut(const std::function<AuxSphereSet*(std::uint32_t curve)>& sinkOf) {
  AuxSphereSet keep;
  for (std::size_t k = 0; k < m_aux.size(); ++k) {
    AuxSphereSet* sink = sinkOf(m_aux.records[k].curveIndex);
    (sink ? *sink : keep).push_back(m_aux.vertices[k], m_aux.records[k]);
  }
  m_aux = std::move(keep);
}

void EmbreeTraceableScene::extendBySpheres(Aabb& box, const std::vector<glm::vec4>& v) {
  for (const glm::vec4& p : v) {
    const Vec3 c(p), r(std::abs(static_cast<double>(p.w)));
    box.extend(c - r);
    box.extend(c + r);
  }
}

Affine EmbreeTraceableScene::interpolatePoses(const std::vector<Affine>& poses, float time) {
  const int k = static_cast<int>(poses.size());
  if (k <= 1) return poses.front();
  // Embree's time-segment lookup: segment floor(t (K - 1)), fraction within it.
  const float ftime = std::clamp(time, 0.0f, 1.0f) * static_cast<float>(k - 1);
  const int i = std::clamp(static_cast<int>(std::floor(ftime)), 0, k - 2);
  const double f = static_cast<double>(ftime - static_cast<float>(i));
  const Affine& a = poses[static_cast<std::size_t>(i)];
  const Affine& b = poses[static_cast<std::size_t>(i) + 1];
  return Affine{(1.0 - f) * a.linear + f * b.linear, (1.0 - f) * a.offset + f * b.offset};
}

Affine EmbreeTraceableScene::MovingPart::at(float time) const { return interpolatePoses(poses, time); }

std::vector<Affine> EmbreeTraceableScene::posesFor(const MotionPath& motion, Interval shutter, const Aabb& localBox) {
  const double size = 0.5 * glm::length(localBox.diagonal());
  const int count = chooseTimeSteps(motion, shutter, localBox, kMotionTolerance * std::max(size, 1e-9),
                                    RTC_MAX_TIME_STEP_COUNT);
  std::vector<Affine> poses;
  for (int k = 0; k < count; ++k) poses.push_back(motion.poseAt(timeStepTime(shutter, k, count)).affine());
  return poses;
}

void EmbreeTraceableScene::splitMovingGeometry(const SceneDesc& desc) {
  if (!hasMovingGeometry(desc)) return;
  // Owner key: (is object, index). Every part of one owner shares its poses.
  std::map<std::pair<bool, std::uint32_t>, std::vector<std::size_t>> owners;
  auto newPart = [&](GeomKind kind, bool object, std::uint32_t owner) -> MovingPart& {
    owners[{object, owner}].push_back(m_moving.size());
    m_moving.push_back(std::make_unique<MovingPart>());
    m_moving.back()->kind = kind;
    m_moving.back()->owner = owner;
    return *m_moving.back();
  };
  // Curves in a motion instance (embree_instances.cpp) are drawn as static ones there.
  auto curveMoves = [&](std::uint32_t c) {
    return desc.curves[c].motion != nullptr && m_curveInfo[c].instance < 0;
  };
  auto objectMoves = [&](std::uint32_t o) { return desc.objects[o].motion != nullptr; };

  for (std::uint32_t c = 0; c < desc.curves.size(); ++c) {
    if (!curveMoves(c)) continue;
    m_curveInfo[c].moving = static_cast<std::int32_t>(m_moving.size());
    newPart(GeomKind::Curve, false, c);
  }

  // Caps, joints and overlay points: one part per moving curve, static ones keep their order.
  {
    std::map<std::uint32_t, MovingPart*> parts;
    moveAuxSpheresOut([&](std::uint32_t c) -> AuxSphereSet* {
      if (!curveMoves(c)) return nullptr;
      MovingPart*& p = parts[c];
      if (!p) p = &newPart(GeomKind::AuxSpheres, false, c);
      return &p->aux;
    });
  }

  // Overlay tubes and cones. A segment uses vertices i and i + 1 (neighbour flags rely on
  // that), so vertices are renumbered in order of first use, which keeps chains contiguous.
  for (auto [set, kind] :
       {std::pair{&m_lines, GeomKind::OverlayLines}, std::pair{&m_cones, GeomKind::OverlayCones}}) {
    std::map<std::uint32_t, MovingPart*> parts;
    LineSet keep;
    std::vector<std::int64_t> renumbered(set->vertices.size(), -1);
    for (std::size_t k = 0; k < set->indices.size(); ++k) {
      const std::uint32_t c = set->records[k].curveIndex;
      LineSet* target = &keep;
      if (curveMoves(c)) {
        MovingPart*& p = parts[c];
        if (!p) p = &newPart(kind, false, c);
        target = &p->lines;
      }
      const std::uint32_t first = set->indices[k];
      for (std::uint32_t v : {first, first + 1}) {
        if (renumbered[v] < 0) {
          renumbered[v] = static_cast<std::int64_t>(target->vertices.size());
          target->vertices.push_back(set->vertices[v]);
        }
      }
      CT_CHECK(renumbered[first + 1] == renumbered[first] + 1);
      target->indices.push_back(static_cast<std::uint32_t>(renumbered[first]));
      target->flags.push_back(set->flags[k]);
      target->records.push_back(set->records[k]);
    }
    *set = std::move(keep);
  }

  // Objects: one part each.
  {
    std::vector<glm::vec4> keepVertices;
    std::vector<ObjectPrim> keepPrims;
    for (std::size_t k = 0; k < m_spherePrims.size(); ++k) {
      if (!objectMoves(m_spherePrims[k].objectIndex)) {
        keepVertices.push_back(m_sphereVertices[k]);
        keepPrims.push_back(m_spherePrims[k]);
        continue;
      }
      MovingPart& p = newPart(GeomKind::ObjectSpheres, true, m_spherePrims[k].objectIndex);
      p.vertices = {m_sphereVertices[k]};
      p.prim = m_spherePrims[k];
    }
    m_sphereVertices = std::move(keepVertices);
    m_spherePrims = std::move(keepPrims);
  }
  {
    std::vector<glm::vec4> keepVertices;
    std::vector<std::array<std::uint32_t, 4>> keepQuads;
    std::vector<ObjectPrim> keepPrims;
    for (std::size_t k = 0; k < m_quadPrims.size(); ++k) {
      const auto& q = m_quadIndices[k];
      if (!objectMoves(m_quadPrims[k].objectIndex)) {
        const auto base = static_cast<std::uint32_t>(keepVertices.size());
        for (std::uint32_t v : q) keepVertices.push_back(m_quadVertices[v]);
        keepQuads.push_back({base, base + 1, base + 2, base + 3});
        keepPrims.push_back(m_quadPrims[k]);
        continue;
      }
      MovingPart& p = newPart(GeomKind::Quads, true, m_quadPrims[k].objectIndex);
      for (std::uint32_t v : q) p.vertices.push_back(m_quadVertices[v]);
      p.quads = {{0, 1, 2, 3}};
      p.prim = m_quadPrims[k];
    }
    m_quadVertices = std::move(keepVertices);
    m_quadIndices = std::move(keepQuads);
    m_quadPrims = std::move(keepPrims);
  }
  {
    std::vector<MeshData> keep;
    for (MeshData& mesh : m_meshes) {
      if (!objectMoves(mesh.prim.objectIndex)) {
        keep.push_back(std::move(mesh));
        continue;
      }
      MovingPart& p = newPart(GeomKind::Mesh, true, mesh.prim.objectIndex);
      p.prim = mesh.prim;
      p.mesh = std::move(mesh);
    }
    m_meshes = std::move(keep);
  }

  // Poses per owner, from the size of everything it moves, then the step buffers.
  const Interval shutter = shutterInterval(desc);
  for (const auto& [key, partIndices] : owners) {
    const auto [object, index] = key;
    Aabb box;
    if (!object) extendBySpheres(box, tracedCurve(index).vertices);
    for (std::size_t pi : partIndices) {
      const MovingPart& p = *m_moving[pi];
      extendBySpheres(box, p.vertices);
      extendBySpheres(box, p.aux.vertices);
      extendBySpheres(box, p.lines.vertices);
      extendBySpheres(box, p.mesh.vertices);
    }
    const MotionPath& motion = object ? *desc.objects[index].motion : *desc.curves[index].motion;
    const std::vector<Affine> poses = posesFor(motion, shutter, box);
    for (std::size_t pi : partIndices) {
      MovingPart& p = *m_moving[pi];
      p.poses = poses;
      for (const Affine& a : poses) {
        switch (p.kind) {
          case GeomKind::Curve: {
            const CurveBuffers& b = tracedCurve(p.owner);
            p.stepVertices.push_back(moveAll(a, b.vertices, true));
            if (!b.tangents.empty()) p.stepTangents.push_back(moveAll(a, b.tangents, false));
            if (!b.normals.empty()) p.stepNormals.push_back(moveAll(a, b.normals, false));
            break;
          }
          case GeomKind::OverlayLines:
          case GeomKind::OverlayCones:
            p.stepVertices.push_back(moveAll(a, p.lines.vertices, true));
            break;
          case GeomKind::Mesh:
            p.stepVertices.push_back(moveAll(a, p.mesh.vertices, true));
            break;
          case GeomKind::AuxSpheres:
            p.stepVertices.push_back(moveAll(a, p.aux.vertices, true));
            break;
          default:
            p.stepVertices.push_back(moveAll(a, p.vertices, true));
        }
      }
    }
  }
}

void EmbreeTraceableScene::bindMovingCurve(RTCGeometry g, std::size_t curve) {
  const MovingPart& p = *m_moving[static_cast<std::size_t>(m_curveInfo[curve].moving)];
  const auto steps = static_cast<unsigned>(p.poses.size());
  if (steps > 1) rtcSetGeometryTimeStepCount(g, steps);
  constexpr unsigned vec4Size = sizeof(glm::vec4);
  for (unsigned k = 0; k < steps; ++k) {
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, k, RTC_FORMAT_FLOAT4,
                               p.stepVertices[k].data(), 0, vec4Size, p.stepVertices[k].size());
    if (!p.stepTangents.empty()) {
      rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_TANGENT, k, RTC_FORMAT_FLOAT4,
                                 p.stepTangents[k].data(), 0, vec4Size, p.stepTangents[k].size());
    }
    if (!p.stepNormals.empty()) {
      rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_NORMAL, k, RTC_FORMAT_FLOAT3,
                                 p.stepNormals[k].data(), 0, vec4Size, p.stepNormals[k].size());
    }
  }
}

void EmbreeTraceableScene::commitMovingGeometries() {
  if (m_moving.empty()) return;
  RTCDevice dev = m_device.get();
  constexpr unsigned vec4Size = sizeof(glm::vec4);
  for (std::size_t pi = 0; pi < m_moving.size(); ++pi) {
    MovingPart& p = *m_moving[pi];
    RTCGeometryType type = RTC_GEOMETRY_TYPE_SPHERE_POINT;
    RTCFormat vertexFormat = RTC_FORMAT_FLOAT4;
    switch (p.kind) {
      case GeomKind::Curve:  // made by commitCurveGroups (embree_scene.cpp)
      case GeomKind::CurveGroup:
      case GeomKind::CurveChords:
      case GeomKind::Instance:
        continue;
      case GeomKind::AuxSpheres:
      case GeomKind::ObjectSpheres:
        break;
      case GeomKind::OverlayLines:
        type = RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE;
        break;
      case GeomKind::OverlayCones:
        type = RTC_GEOMETRY_TYPE_CONE_LINEAR_CURVE;
        break;
      case GeomKind::Quads:
        type = RTC_GEOMETRY_TYPE_QUAD;
        vertexFormat = RTC_FORMAT_FLOAT3;
        break;
      case GeomKind::Mesh:
        type = RTC_GEOMETRY_TYPE_TRIANGLE;
        vertexFormat = RTC_FORMAT_FLOAT3;
        break;
    }
    GeometryRef g(rtcNewGeometry(dev, type));
    const auto steps = static_cast<unsigned>(p.poses.size());
    if (steps > 1) rtcSetGeometryTimeStepCount(g.get(), steps);
    for (unsigned k = 0; k < steps; ++k) {
      rtcSetSharedGeometryBuffer(g.get(), RTC_BUFFER_TYPE_VERTEX, k, vertexFormat,
                                 p.stepVertices[k].data(), 0, vec4Size, p.stepVertices[k].size());
    }
    switch (p.kind) {
      case GeomKind::AuxSpheres:
        rtcSetGeometryUserData(g.get(), &p);
        rtcSetGeometryIntersectFilterFunction(g.get(), &EmbreeTraceableScene::movingAuxFilter);
        rtcSetGeometryOccludedFilterFunction(g.get(), &EmbreeTraceableScene::movingAuxFilter);
        break;
      case GeomKind::OverlayLines:
      case GeomKind::OverlayCones:
        rtcSetSharedGeometryBuffer(g.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT,
                                   p.lines.indices.data(), 0, sizeof(std::uint32_t),
                                   p.lines.indices.size());
        rtcSetSharedGeometryBuffer(g.get(), RTC_BUFFER_TYPE_FLAGS, 0, RTC_FORMAT_UCHAR,
                                   p.lines.flags.data(), 0, 1, p.lines.flags.size());
        break;
      case GeomKind::Quads:
        rtcSetSharedGeometryBuffer(g.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4,
                                   p.quads.data(), 0, sizeof(p.quads[0]), p.quads.size());
        break;
      case GeomKind::Mesh:
        rtcSetSharedGeometryBuffer(g.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                   p.mesh.triangles.data(), 0, sizeof(p.mesh.triangles[0]),
                                   p.mesh.triangles.size());
        break;
      default:
        break;
    }
    attach(g.get(), p.kind, p.owner);
    m_geoms.back().part = static_cast<std::int32_t>(pi);
  }
  m_errors.throwIfError("creating the moving geometries");
}

void EmbreeTraceableScene::movingAuxFilter(const RTCFilterFunctionNArguments* args) {
  const auto* part = static_cast<const MovingPart*>(args->geometryUserPtr);
  const unsigned n = args->N;
  for (unsigned i = 0; i < n; ++i) {
    if (args->valid[i] != -1) continue;
    const std::uint32_t k = RTCHitN_primID(args->hit, n, i);
    const AuxSphere& s = part->aux.records[k];
    if (s.facing == 0) continue;
    const Affine a = part->at(RTCRayN_time(args->ray, n, i));
    const Vec3 o(RTCRayN_org_x(args->ray, n, i), RTCRayN_org_y(args->ray, n, i),
                 RTCRayN_org_z(args->ray, n, i));
    const Vec3 d(RTCRayN_dir_x(args->ray, n, i), RTCRayN_dir_y(args->ray, n, i),
                 RTCRayN_dir_z(args->ray, n, i));
    const Vec3 x = o + static_cast<double>(RTCRayN_tfar(args->ray, n, i)) * d;
    // As auxSphereFilter: only the outer half of an end cap is a surface.
    const Vec3 center = a.applyPoint(Vec3(part->aux.vertices[k]));
    if (glm::dot(x - center, a.applyVector(s.axis())) < 0.0) args->valid[i] = 0;
  }
}

void EmbreeTraceableScene::fillMovingHit(const Ray& ray, const RTCRayHit& rh, const Vec3& x,
                                         const Vec3& d, const Vec3& ng, SurfaceHit& hit) const {
  const MovingPart& p = *m_moving[static_cast<std::size_t>(m_geoms[rh.hit.geomID].part)];
  const Affine a = p.at(ray.time);
  const std::uint32_t prim = rh.hit.primID;
  switch (p.kind) {
    case GeomKind::CurveGroup:
    case GeomKind::CurveChords:
    case GeomKind::Instance:
      CT_CHECK(false && "curve groups and instances have no moving part");
      return;
    case GeomKind::Curve: {
      // The one segment hit, with its control points where Embree had them at this time.
      const CurveBuffers& b = p.curve;
      CurveBuffers seg = emptyLike(b);
      const std::size_t first = b.indices[prim];
      const std::size_t count =
          b.basis == CurveBasis::Linear || b.basis == CurveBasis::Hermite ? 2 : 4;
      for (std::size_t k = first; k < first + count; ++k) {
        seg.vertices.push_back(movePoint(a, b.vertices[k]));
        if (!b.tangents.empty()) seg.tangents.push_back(moveVector(a, b.tangents[k]));
        if (!b.normals.empty()) seg.normals.push_back(moveVector(a, b.normals[k]));
      }
      seg.indices = {0};
      if (!b.flags.empty()) seg.flags = {b.flags[prim]};
      seg.segmentRange = {b.segmentRange[prim]};
      fillCurveHit(seg, p.owner, 0, rh.hit.u, x, d, ng, hit);
      return;
    }
    case GeomKind::AuxSpheres: {
      const AuxSphere& s = p.aux.records[prim];
      const glm::vec4 v = p.aux.vertices[prim];
      const Vec3 center = a.applyPoint(Vec3(v));
      const Vec3 tangent0 = safeNormalize(a.applyVector(Vec3(s.tangent)), Vec3(0.0));
      const Vec3 n = safeNormalize(x - center, ng);
      const Vec3 tangent = tangent0 == Vec3(0.0)
                               ? anyPerpendicular(n)
                               : perpendicularPart(tangent0, n, anyPerpendicular(n));
      setFrame(hit, center + static_cast<double>(v.w) * n, n, n, tangent);
      hit.kind = s.overlay ? SurfaceHit::Kind::Overlay : SurfaceHit::Kind::Curve;
      hit.curveIndex = s.curveIndex;
      hit.curveParam = s.param;
      hit.material = s.material;
      hit.radius = v.w;
      if (!s.overlay && tangent0 != Vec3(0.0))
        hit.across = static_cast<float>(acrossOf(n, tangent0, d));
      return;
    }
    case GeomKind::OverlayLines:
    case GeomKind::OverlayCones: {
      const glm::vec4 va = p.lines.vertices[p.lines.indices[prim]],
                      vb = p.lines.vertices[p.lines.indices[prim] + 1];
      fillLineHit(p.lines.records[prim], a.applyPoint(Vec3(va)), a.applyPoint(Vec3(vb)), va.w, vb.w, rh.hit.u,
                  x, d, ng, hit);
      return;
    }
    case GeomKind::ObjectSpheres: {
      const glm::vec4 s = p.vertices[prim];
      const Vec3 c = a.applyPoint(Vec3(s));
      const Vec3 n = safeNormalize(x - c, ng);
      const Vec3 tangent = perpendicularPart(glm::cross(Vec3(0, 1, 0), n), n, anyPerpendicular(n));
      setFrame(hit, c + static_cast<double>(s.w) * n, n, n, tangent);
      hit.kind = SurfaceHit::Kind::Object;
      hit.objectIndex = p.prim.objectIndex;
      hit.material = p.prim.material;
      hit.radius = s.w;
      return;
    }
    case GeomKind::Quads: {
      const auto& q = p.quads[prim];
      const Vec3 p0 = a.applyPoint(Vec3(p.vertices[q[0]])),
                 p1 = a.applyPoint(Vec3(p.vertices[q[1]]));
      const Vec3 p3 = a.applyPoint(Vec3(p.vertices[q[3]]));
      const Vec3 e1 = p1 - p0, e2 = p3 - p0;
      Vec3 n = safeNormalize(glm::cross(e1, e2), ng);
      if (glm::dot(n, d) > 0.0) n = -n;  // two-sided: face the incoming ray
      setFrame(hit, x - glm::dot(x - p0, n) * n, n, n, safeNormalize(e1, anyPerpendicular(n)));
      hit.kind = SurfaceHit::Kind::Object;
      hit.objectIndex = p.prim.objectIndex;
      hit.material = p.prim.material;
      return;
    }
    case GeomKind::Mesh: {
      const auto& tri = p.mesh.triangles[prim];
      const Vec3 p0 = a.applyPoint(Vec3(p.mesh.vertices[tri[0]])),
                 p1 = a.applyPoint(Vec3(p.mesh.vertices[tri[1]]));
      const Vec3 p2 = a.applyPoint(Vec3(p.mesh.vertices[tri[2]]));
      const double u = rh.hit.u, v = rh.hit.v;
      Vec3 n = safeNormalize(glm::cross(p1 - p0, p2 - p0), ng);
      if (glm::dot(n, d) > 0.0) n = -n;
      setFrame(hit, (1.0 - u - v) * p0 + u * p1 + v * p2, n, n,
               safeNormalize(p1 - p0, anyPerpendicular(n)));
      hit.kind = SurfaceHit::Kind::Object;
      hit.objectIndex = p.prim.objectIndex;
      hit.material = p.prim.material;
      return;
    }
  }
}

}  // namespace ct
