// Shared motion for EmbreeTraceableScene (see MotionInstance in embree_scene.h). The
// curves of one motion are ordinary static curves of a child scene in the motion's local
// frame: split for tracing, merged per curve type, with their end caps and kink joints.
// One instance geometry in the top-level scene carries the K poses chooseTimeSteps picks
// for the whole group as its time-step transforms. Embree interpolates those 3x4 matrices
// linearly at the ray's time (interpolatePoses does the same), traces the ray mapped into
// the local frame and reports the child's geometry, primitive and object-space normal;
// hits are reconstructed there like static ones and mapped back to the world.
//
// Only motions shared by two or more curves take this path, and only when none of them
// draws an overlay (control polygons, arrows): a single moving curve keeps its
// per-vertex time steps (embree_motion.cpp), which move the control points exactly and
// keep the radius, where an interpolated rotation matrix would scale it slightly.

#include "geometry/embree_scene.h"

#include "curves/check.h"
#include "geometry/hit_frame.h"
#include "scene/scene_time.h"

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <cmath>
#include <unordered_map>

namespace ct {

using namespace hitframe;

void EmbreeTraceableScene::gatherMotionInstances(const SceneDesc& desc) {
  if (!hasMovingGeometry(desc)) return;
  const std::size_t n = desc.curves.size();
  std::vector<char> drawsOverlay(n, 0);
  for (const LineSet* set : {&m_lines, &m_cones}) {
    for (const LineRecord& r : set->records) drawsOverlay[r.curveIndex] = 1;
  }
  for (const AuxSphere& a : m_aux.records) {
    if (a.overlay) drawsOverlay[a.curveIndex] = 1;
  }
  // Members per motion, motions in order of their first curve (deterministic numbering).
  std::unordered_map<const MotionPath*, std::size_t> motionIndex;
  std::vector<std::vector<std::uint32_t>> members;
  for (std::uint32_t c = 0; c < n; ++c) {
    const MotionPath* m = desc.curves[c].motion.get();
    if (!m) continue;
    const auto [it, fresh] = motionIndex.try_emplace(m, members.size());
    if (fresh) members.emplace_back();
    members[it->second].push_back(c);
  }
  for (const std::vector<std::uint32_t>& curves : members) {
    if (curves.size() < 2) continue;
    bool overlay = false;
    for (std::uint32_t c : curves) overlay = overlay || drawsOverlay[c];
    if (overlay) continue;
    const auto index = static_cast<std::int32_t>(m_instances.size());
    auto mi = std::make_unique<MotionInstance>();
    mi->scene = SceneRef(rtcNewScene(m_device.get()));
    rtcSetSceneFlags(mi->scene.get(), RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(mi->scene.get(), RTC_BUILD_QUALITY_MEDIUM);
    for (std::uint32_t c : curves) m_curveInfo[c].instance = index;
    mi->motion = desc.curves[curves.front()].motion.get();
    m_instances.push_back(std::move(mi));
  }
  if (m_instances.empty()) return;
  m_errors.throwIfError("creating the motion instance scenes");
  // Their caps and joints go with them, in order.
  moveAuxSpheresOut([&](std::uint32_t c) -> AuxSphereSet* {
    const std::int32_t instance = m_curveInfo[c].instance;
    if (instance < 0) return nullptr;
    return &m_instances[static_cast<std::size_t>(instance)]->aux;
  });
}

void EmbreeTraceableScene::commitMotionInstanceParts(const SceneDesc& desc) {
  if (m_instances.empty()) return;
  const Interval shutter = shutterInterval(desc);
  std::vector<Aabb> boxes(m_instances.size());
  for (const CurveGroup& g : m_groups) {
    if (g.instance >= 0) extendBySpheres(boxes[static_cast<std::size_t>(g.instance)], g.drawn.vertices);
  }
  for (std::size_t j = 0; j < m_instances.size(); ++j) {
    MotionInstance& mi = *m_instances[j];
    extendBySpheres(boxes[j], mi.aux.vertices);
    if (!mi.aux.empty()) attachAuxSpheres(mi.aux, static_cast<std::int32_t>(j));
    // One motion for the whole group, its steps chosen for the group's size.
    mi.poses = posesFor(*mi.motion, shutter, boxes[j]);
  }
  m_errors.throwIfError("creating the motion instance geometries");
}

void EmbreeTraceableScene::commitMotionInstances() {
  for (std::size_t j = 0; j < m_instances.size(); ++j) {
    MotionInstance& mi = *m_instances[j];
    if (mi.geoms.empty()) continue;  // curves without segments: nothing to trace
    rtcCommitScene(mi.scene.get());
    GeometryRef g(rtcNewGeometry(m_device.get(), RTC_GEOMETRY_TYPE_INSTANCE));
    rtcSetGeometryInstancedScene(g.get(), mi.scene.get());
    const auto steps = static_cast<unsigned>(mi.poses.size());
    if (steps > 1) rtcSetGeometryTimeStepCount(g.get(), steps);
    for (unsigned k = 0; k < steps; ++k) {
      const Affine& a = mi.poses[k];
      float m[12];  // column-major 3x4: the linear map's columns, then the offset
      for (int c = 0; c < 3; ++c) {
        for (int r = 0; r < 3; ++r) m[3 * c + r] = static_cast<float>(a.linear[c][r]);
        m[9 + c] = static_cast<float>(a.offset[c]);
      }
      rtcSetGeometryTransform(g.get(), k, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, m);
    }
    attach(g.get(), GeomKind::Instance, static_cast<std::uint32_t>(j));
  }
  m_errors.throwIfError("building the motion instances");
}

void EmbreeTraceableScene::fillInstanceHit(const Ray& ray, const RTCRayHit& rh, SurfaceHit& hit) const {
  const GeomInfo& inst = m_geoms[rh.hit.instID[0]];
  CT_CHECK(inst.kind == GeomKind::Instance);
  const MotionInstance& mi = *m_instances[inst.index];
  // The ray in the local frame at its time; Embree's t is the same in both frames.
  const Affine a = interpolatePoses(mi.poses, ray.time);
  const glm::dmat3 toLocal = glm::inverse(a.linear);
  const Vec3 o = toLocal * (Vec3(ray.origin) - a.offset);
  const Vec3 dl = toLocal * Vec3(ray.direction);
  const Vec3 x = o + static_cast<double>(rh.ray.tfar) * dl;
  const Vec3 dn = safeNormalize(dl, Vec3(0, 0, 1));
  const Vec3 ng = safeNormalize(Vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z), -dn);
  const GeomInfo& g = mi.geoms[rh.hit.geomID];
  const std::uint32_t prim = rh.hit.primID;
  if (g.kind == GeomKind::CurveGroup) {
    const CurveGroup& group = m_groups[g.index];
    fillCurveHit(group.drawn, group.curveOf[prim], prim, rh.hit.u, x, dn, ng, hit);
  } else {
    CT_CHECK(g.kind == GeomKind::AuxSpheres);
    fillAuxSphereHit(mi.aux, prim, x, dn, ng, hit);
  }
  // Back to the world: points and tangents by the pose, normals by its inverse transpose
  // (the interpolated matrix of a turning motion is not quite a rotation).
  const glm::dmat3 normalMap = glm::transpose(toLocal);
  const Vec3 ngWorld = safeNormalize(normalMap * Vec3(hit.geometricNormal), Vec3(hit.geometricNormal));
  setFrame(hit, a.applyPoint(Vec3(hit.position)), ngWorld,
           safeNormalize(normalMap * Vec3(hit.shadingNormal), ngWorld),
           safeNormalize(a.linear * Vec3(hit.tangent), Vec3(hit.tangent)));
}

}  // namespace ct
