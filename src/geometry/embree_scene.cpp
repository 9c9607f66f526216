#include "geometry/embree_scene.h"

#include "curves/check.h"
#include "geometry/chords.h"
#include "geometry/curve_checks.h"
#include "geometry/flat_tessellation.h"
#include "geometry/curve_lowering.h"
#include "geometry/curve_split.h"
#include "geometry/overlay_geometry.h"
#include "scene/scene_time.h"

#include <glm/geometric.hpp>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <malloc.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace ct {

namespace {

static_assert(kNeighborLeft == RTC_CURVE_FLAG_NEIGHBOR_LEFT && kNeighborRight == RTC_CURVE_FLAG_NEIGHBOR_RIGHT,
              "neutral neighbour flags must match Embree's");

/// The Embree geometry type of a lowered curve: basis x cross-section.
RTCGeometryType curveGeometryType(CurveBasis basis, CurveStyle style) {
  switch (basis) {
    case CurveBasis::Linear:
      if (style == CurveStyle::Round) return RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE;
      if (style == CurveStyle::Cone) return RTC_GEOMETRY_TYPE_CONE_LINEAR_CURVE;
      if (style == CurveStyle::Flat) return RTC_GEOMETRY_TYPE_FLAT_LINEAR_CURVE;
      break;
    case CurveBasis::Bezier:
      if (style == CurveStyle::Round) return RTC_GEOMETRY_TYPE_ROUND_BEZIER_CURVE;
      if (style == CurveStyle::Flat) return RTC_GEOMETRY_TYPE_FLAT_BEZIER_CURVE;
      if (style == CurveStyle::NormalOriented) return RTC_GEOMETRY_TYPE_NORMAL_ORIENTED_BEZIER_CURVE;
      break;
    case CurveBasis::BSpline:
      if (style == CurveStyle::Round) return RTC_GEOMETRY_TYPE_ROUND_BSPLINE_CURVE;
      if (style == CurveStyle::Flat) return RTC_GEOMETRY_TYPE_FLAT_BSPLINE_CURVE;
      if (style == CurveStyle::NormalOriented) return RTC_GEOMETRY_TYPE_NORMAL_ORIENTED_BSPLINE_CURVE;
      break;
    case CurveBasis::Hermite:
      if (style == CurveStyle::Round) return RTC_GEOMETRY_TYPE_ROUND_HERMITE_CURVE;
      if (style == CurveStyle::Flat) return RTC_GEOMETRY_TYPE_FLAT_HERMITE_CURVE;
      break;
    case CurveBasis::CatmullRom:
      if (style == CurveStyle::Round) return RTC_GEOMETRY_TYPE_ROUND_CATMULL_ROM_CURVE;
      if (style == CurveStyle::Flat) return RTC_GEOMETRY_TYPE_FLAT_CATMULL_ROM_CURVE;
      if (style == CurveStyle::NormalOriented) return RTC_GEOMETRY_TYPE_NORMAL_ORIENTED_CATMULL_ROM_CURVE;
      break;
  }
  CT_CHECK(false && "no Embree geometry for this basis and style");
  return RTC_GEOMETRY_TYPE_ROUND_BEZIER_CURVE;
}

glm::vec4 xyzr(const Vec3& p, double r) {
  return {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z), static_cast<float>(r)};
}

Vec3 safeNormalize(const Vec3& v) {
  const double l = glm::length(v);
  return l > 0.0 ? v / l : Vec3(0.0);
}

double maxAbs(const Vec3& p) { return std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}); }

std::string objectLabel(const ObjectDesc& o, std::size_t index) {
  std::ostringstream out;
  out << "object #" << index;
  if (!o.loc.file.empty()) {
    out << " (" << o.loc.file;
    if (o.loc.line > 0) out << ":" << o.loc.line;
    out << ")";
  }
  return out.str();
}

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#define CT_CPU_HAS(feature) (__builtin_cpu_supports(feature) != 0)
#else
#define CT_CPU_HAS(feature) false
#endif

/// Embree 3 reports no ISA name; derive it from the native packet widths it
/// supports on this CPU (16: AVX-512, 8: AVX/AVX2, 4: SSE).
std::string detectIsa(RTCDevice device) {
  if (rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED) && CT_CPU_HAS("avx512f")) return "AVX512";
  if (rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED) && CT_CPU_HAS("avx")) {
    return CT_CPU_HAS("avx2") ? "AVX2" : "AVX";
  }
  return CT_CPU_HAS("sse4.2") ? "SSE4.2" : "SSE2";
}

}  // namespace

GeometryOptions geometryOptionsFor(const SceneDesc& desc, int threads) {
  GeometryOptions o;
  o.imageHeight = desc.film.height;
  o.threads = threads;
  o.split.enabled = desc.geometry.split;
  o.split.lengthRatio = desc.geometry.splitLengthRatio;
  o.split.maxTurnDegrees = desc.geometry.splitMaxTurnDegrees;
  o.split.maxPieces = desc.geometry.splitMaxPieces;
  o.split.piecesPerRay = desc.geometry.splitPiecesPerRay;
  o.chordTolerance = desc.geometry.chordTolerance;
  o.chordPixelTolerance = desc.geometry.chordPixelTolerance;
  o.chordsPerRay = desc.geometry.chordsPerRay;
  const bool pathTraced = desc.integrator.type == IntegratorDesc::Type::Path;
  o.split.refinePiecesPerRay = desc.geometry.splitRefinePiecesPerRay.value_or(pathTraced ? CurveSplit{}.refinePiecesPerRay : 0.0);
  // Rays per camera sample: one for the debug view, a camera and an occlusion ray for AO,
  // about three for the path tracer (camera, shadow and continuation rays, most paths short).
  const double perSample = desc.integrator.type == IntegratorDesc::Type::Debug ? 1.0
                           : desc.integrator.type == IntegratorDesc::Type::Ao  ? 2.0
                                                                               : 3.0;
  o.split.expectedRays = static_cast<double>(desc.film.width) * desc.film.height * desc.film.spp * perSample;
  return o;
}

std::unique_ptr<TraceableScene> TraceableScene::build(const SceneDesc& desc, const GeometryOptions& options,
                                                      const std::function<void(const std::string&)>& warn) {
  return std::make_unique<EmbreeTraceableScene>(desc, options, warn);
}

EmbreeTraceableScene::EmbreeTraceableScene(const SceneDesc& desc, const GeometryOptions& options,
                                           const std::function<void(const std::string&)>& warn)
    : m_threads(options.threads) {
  const auto start = std::chrono::steady_clock::now();
  std::string config = "verbose=0";
  if (options.threads > 0) config += ",threads=" + std::to_string(options.threads);
  // Lets a render take another CPU's SIMD path (e.g. "isa=avx2" on an AVX-512 machine), which
  // is how the regression suite checks its cross-ISA thresholds (README, "Regression suite").
  if (const char* extra = std::getenv(kEmbreeConfigEnv); extra && *extra) config += std::string(",") + extra;
  m_device = DeviceRef(rtcNewDevice(config.c_str()));
  if (!m_device) {
    throw std::runtime_error(std::string("Embree error ") + embreeErrorName(rtcGetDeviceError(nullptr)) +
                             " while creating the device (config \"" + config + "\")");
  }
  m_errors.attach(m_device.get());
  m_scene = SceneRef(rtcNewScene(m_device.get()));
  // Robust mode: Embree avoids optimisations that reduce arithmetic accuracy.
  rtcSetSceneFlags(m_scene.get(), RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(m_scene.get(), RTC_BUILD_QUALITY_MEDIUM);
  m_errors.throwIfError("creating the scene");

  lowerCurves(desc, options, warn);
  addCurveSpheres(desc);
  addOverlays(desc);
  addObjects(desc);
  gatherMotionInstances(desc);
  splitMovingGeometry(desc);
  for (std::size_t i = 0; i < m_curves.size(); ++i) {
    const StagedCurve& sc = staged(i);
    m_stats.curveSegments += sc.staged ? sc.lowered : m_curves[i]->segmentCount();
    m_stats.tracedSegments += sc.staged ? sc.segments : tracedCurve(i).segmentCount();
  }
  commitGeometries();
  commitMovingGeometries();
  commitMotionInstanceParts(desc);
  // The geometries hold everything hits need from here on (move-assigned temporaries: the
  // storage goes too, which `= {}` would keep).
  m_curves = std::vector<std::unique_ptr<CurveBuffers>>();
  m_drawn = std::vector<std::unique_ptr<CurveBuffers>>();
  m_staged = std::vector<StagedBlock>();
  // Hand the freed build buffers back before Embree allocates the BVH (its memory does not
  // come from malloc's free lists): 10^6 strands peak 76 MiB lower, for 15 ms.
  malloc_trim(0);
  const auto bvhStart = std::chrono::steady_clock::now();
  m_stats.lowerSeconds = std::chrono::duration<double>(bvhStart - start).count();
  commitMotionInstances();  // their scenes' BVHs first: an instance needs a committed scene
  rtcCommitScene(m_scene.get());
  m_stats.bvhSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - bvhStart).count();
  m_errors.throwIfError("building the BVH");

  RTCBounds b;
  rtcGetSceneBounds(m_scene.get(), &b);
  if (!m_geoms.empty() && b.lower_x <= b.upper_x) {
    m_bounds.extend(Vec3(b.lower_x, b.lower_y, b.lower_z));
    m_bounds.extend(Vec3(b.upper_x, b.upper_y, b.upper_z));
    m_sceneScale = static_cast<float>(std::max(maxAbs(m_bounds.lo), maxAbs(m_bounds.hi)));
  }

  m_stats.isa = detectIsa(m_device.get());
  for (const CurveGroup& g : m_groups) {
    m_stats.bytes += g.drawn.bytes() + g.curveOf.size() * sizeof(std::uint32_t) +
                     g.chordVertices.size() * sizeof(glm::vec4) + g.chordFlags.size() +
                     (g.chordIndices.size() + g.chordPiece.size() + g.chordFirst.size()) * sizeof(std::uint32_t);
  }
  for (const auto& p : m_moving) {
    m_stats.bytes += p->curve.bytes();
    for (const auto* steps : {&p->stepVertices, &p->stepTangents, &p->stepNormals}) {
      for (const std::vector<glm::vec4>& v : *steps) m_stats.bytes += v.size() * sizeof(glm::vec4);
    }
  }
  m_stats.bytes += m_aux.size() * (sizeof(glm::vec4) + sizeof(AuxSphere));
  for (const auto& mi : m_instances) m_stats.bytes += mi->aux.size() * (sizeof(glm::vec4) + sizeof(AuxSphere));
  for (const LineSet* s : {&m_lines, &m_cones}) {
    m_stats.bytes += s->vertices.size() * sizeof(glm::vec4) + s->indices.size() * sizeof(std::uint32_t) +
                     s->flags.size() + s->records.size() * sizeof(LineRecord);
  }
  m_stats.bytes += m_sphereVertices.size() * sizeof(glm::vec4) + m_quadVertices.size() * sizeof(glm::vec4) +
                   m_quadIndices.size() * sizeof(m_quadIndices[0]);
  for (const MeshData& m : m_meshes) {
    m_stats.bytes += m.vertices.size() * sizeof(glm::vec4) + m.triangles.size() * sizeof(m.triangles[0]);
  }
  m_stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void EmbreeTraceableScene::lowerCurves(const SceneDesc& desc, const GeometryOptions& options,
                                       const std::function<void(const std::string&)>& warn) {
  const std::size_t n = desc.curves.size();
  m_curves.resize(n);
  m_curveInfo.resize(n);
  m_drawn.resize(n);
  // Blocks of curves, each handled by one thread in curve order; the size only changes how
  // the work is cut, not the result.
  m_blockSize = std::clamp<std::size_t>(n / 64, 256, 4096);
  const std::size_t blocks = (n + m_blockSize - 1) / m_blockSize;
  m_staged.assign(blocks, StagedBlock{});
  auto forBlocks = [&](const std::function<void(std::size_t, std::size_t, std::size_t)>& body) {
    parallelFor(blocks, [&](std::size_t j) { body(j, j * m_blockSize, std::min(n, (j + 1) * m_blockSize)); });
  };
  auto plain = [&](std::size_t i) { return !desc.curves[i].motion && !desc.curves[i].overlay.enabled; };

  // The warnings of each block's curves (few: a list per block, not a slot per curve).
  std::vector<std::vector<std::pair<std::size_t, std::string>>> warnings(blocks);
  const CameraDesc camera = cameraAt(desc.camera, shutterInterval(desc).lo);  // a camera on a path: this frame's
  m_chordRule = {options.chordTolerance, options.chordPixelTolerance, camera, options.imageHeight};
  // The buffers Embree is handed for curve i, before splitting; with its warning, if any,
  // added to block j's list when asked.
  auto lowerOne = [&](std::size_t i, std::size_t j, bool withWarning) {
    const auto index = static_cast<std::uint32_t>(i);
    CurveBuffers b = lowerCurve(desc.curves[i], index);
    if (withWarning) {
      std::optional<std::string> w = radiusCurvatureWarning(desc.curves[i], index);
      if (!w && b.tolerance > 0.0 && b.maxError > 1.5 * b.tolerance) {
        std::ostringstream msg;
        msg << curveLabel(desc.curves[i], index) << ": the Bezier conversion stopped at a deviation of "
            << b.maxError << ", above the tolerance " << b.tolerance << " (refinement limit reached)";
        w = msg.str();
      }
      if (w) warnings[j].emplace_back(i, std::move(*w));
    }
    CurveInfo& info = m_curveInfo[i];
    info.material = desc.curves[i].material;
    if (b.style == CurveStyle::Flat) info.tessellationRate = prepareFlatCurve(b, camera, options.imageHeight);
    return b;
  };

  // Long segments are drawn as shorter exact pieces: Embree traces them much faster, but
  // only as many as the rays of the render pay for, and finer ones where the rays pay for
  // those too (curve_split.h). The budgets need the whole scene's piece counts first: plain
  // curves are lowered twice (cheaper than holding them all), the others once and kept.
  CurveSplit split = options.split;
  const bool anyBudget = split.piecesPerRay > 0.0 || split.refinePiecesPerRay > 0.0;
  if (split.enabled && split.maxPieces > 1 && anyBudget && split.expectedRays > 0.0) {
    // Histograms per block, summed (integers: the same on any thread count).
    const std::vector<PieceHistogram> empty = emptyPieceHistograms(split);
    std::vector<std::vector<PieceHistogram>> wanted(blocks, empty);
    forBlocks([&](std::size_t j, std::size_t from, std::size_t to) {
      for (std::size_t i = from; i < to; ++i) {
        if (plain(i)) {
          countWantedPieces(lowerOne(i, j, false), split, wanted[j]);
        } else {
          m_curves[i] = std::make_unique<CurveBuffers>(lowerOne(i, j, true));
          countWantedPieces(*m_curves[i], split, wanted[j]);
        }
      }
    });
    std::vector<PieceHistogram> total = empty;
    for (const auto& block : wanted) {
      for (std::size_t l = 0; l < total.size(); ++l) {
        for (std::size_t k = 0; k < total[l].size(); ++k) total[l][k] += block[l][k];
      }
    }
    const SplitChoice choice = chooseSplit(total, split);
    split = choice.split;
    m_stats.splitRefinements = choice.refinements;
    m_stats.wantedExtraPieces = extraPieces(total[0]);
    for (std::size_t k = 2; k < total[0].size(); ++k) {
      if (static_cast<int>(k) < split.splitFrom) m_stats.unsplitSegments += total[0][k];
    }
  }
  m_stats.split = split;

  forBlocks([&](std::size_t j, std::size_t from, std::size_t to) {
    StagedBlock& block = m_staged[j];
    block.curves.resize(to - from);
    for (std::size_t i = from; i < to; ++i) {
      const bool isPlain = plain(i);
      if (!m_curves[i] && !isPlain) m_curves[i] = std::make_unique<CurveBuffers>(lowerOne(i, j, true));
      CurveBuffers lowered = isPlain ? lowerOne(i, j, true) : CurveBuffers{};
      const CurveBuffers& b = isPlain ? lowered : *m_curves[i];
      CurveBuffers pieces = splitForTracing(b, split);
      if (pieces.segmentCount() > 0 && pieces.style == CurveStyle::Flat) {
        m_curveInfo[i].drawnRate = flatTessellationRate(pieces, camera, options.imageHeight);
      }
      if (!isPlain) {
        if (pieces.segmentCount() > 0) m_drawn[i] = std::make_unique<CurveBuffers>(std::move(pieces));
        continue;
      }
      // Into the block's part of this curve type, as commitCurveGroups would merge it.
      StagedCurve& at = block.curves[i - from];
      at.staged = true;
      at.lowered = static_cast<std::uint32_t>(b.segmentCount());
      const CurveBuffers& traced = pieces.segmentCount() > 0 ? pieces : b;
      // Chains of chords end in spheres and have one at every joint: they need no caps
      // and cannot be open, so curves drawn without caps stay exact. Whether chords are
      // used is decided for the whole scene below, so the caps are kept until then.
      at.chords = desc.curves[i].endCaps ? static_cast<std::uint32_t>(curveChordCount(traced, m_chordRule)) : 0;
      const bool chords = at.chords > 0;
      at.sphere = static_cast<std::uint32_t>(block.spheres.size());
      forEachCurveSphere(b, desc.curves[i], static_cast<std::uint32_t>(i),
                         [&](const glm::vec4& v, const AuxSphere& a) { block.spheres.push_back(v, a); });
      at.spheres = static_cast<std::uint32_t>(block.spheres.size()) - at.sphere;
      if (traced.segmentCount() == 0) continue;
      const int rate = traced.style != CurveStyle::Flat ? 0
                       : pieces.segmentCount() > 0  ? m_curveInfo[i].drawnRate
                                                    : m_curveInfo[i].tessellationRate;
      std::size_t k = 0;
      while (k < block.parts.size() &&
             !(block.parts[k].buffers.basis == traced.basis && block.parts[k].buffers.style == traced.style &&
               block.parts[k].rate == rate && block.parts[k].chords == chords)) {
        ++k;
      }
      if (k == block.parts.size()) block.parts.push_back({emptyLike(traced), rate, chords});
      CurveBuffers& part = block.parts[k].buffers;
      part.minRadius = std::min(part.minRadius, traced.minRadius);
      part.maxRadius = std::max(part.maxRadius, traced.maxRadius);
      at.part = static_cast<std::uint32_t>(k);
      at.vertex = static_cast<std::uint32_t>(part.vertices.size());
      at.vertices = static_cast<std::uint32_t>(traced.vertices.size());
      at.segment = static_cast<std::uint32_t>(part.indices.size());
      at.segments = static_cast<std::uint32_t>(traced.segmentCount());
      part.vertices.insert(part.vertices.end(), traced.vertices.begin(), traced.vertices.end());
      part.tangents.insert(part.tangents.end(), traced.tangents.begin(), traced.tangents.end());
      part.normals.insert(part.normals.end(), traced.normals.begin(), traced.normals.end());
      for (std::uint32_t first : traced.indices) part.indices.push_back(at.vertex + first);
      part.flags.insert(part.flags.end(), traced.flags.begin(), traced.flags.end());
      part.segmentRange.insert(part.segmentRange.end(), traced.segmentRange.begin(), traced.segmentRange.end());
    }
    // Grown by doubling: give the slack back.
    for (StagedPart& p : block.parts) {
      CurveBuffers& part = p.buffers;
      for (auto* v : {&part.vertices, &part.tangents, &part.normals}) v->shrink_to_fit();
      part.indices.shrink_to_fit();
      part.flags.shrink_to_fit();
      part.segmentRange.shrink_to_fit();
    }
    block.spheres.vertices.shrink_to_fit();
    block.spheres.records.shrink_to_fit();
  });
  // Chords trace faster but cost memory and build time per chord, so like pieces they are
  // used only when the render's rays pay for them: all of them or none (sums of integers,
  // the same on any thread count).
  std::size_t chords = 0, chordPieces = 0;
  for (const StagedBlock& block : m_staged) {
    for (const StagedCurve& sc : block.curves) {
      if (sc.chords == 0) continue;
      chords += sc.chords;
      chordPieces += sc.segments;
    }
  }
  const double rays = options.split.expectedRays;
  const bool paid = options.chordsPerRay <= 0.0 || rays <= 0.0 ||
                    static_cast<double>(chords - chordPieces) <= options.chordsPerRay * rays;
  if (!paid) m_stats.wantedChords = chords;
  for (std::size_t i = 0; i < n; ++i) m_curveInfo[i].chords = paid && staged(i).staged && staged(i).chords > 0;
  // Warnings in curve order, one per curve at most (a block's non-plain curves may have
  // been lowered, and warned about, in the budget's pass).
  if (warn) {
    for (auto& list : warnings) {
      std::sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      for (const auto& [curve, message] : list) warn(message);
    }
  }
}

void EmbreeTraceableScene::parallelFor(std::size_t n, const std::function<void(std::size_t)>& body) const {
  if (m_threads == 1 || n < 2) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  tbb::task_arena arena(m_threads > 0 ? m_threads : tbb::task_arena::automatic);
  arena.execute([&] { tbb::parallel_for(std::size_t{0}, n, body); });
}

template <class Emit>
void EmbreeTraceableScene::forEachCurveSphere(const CurveBuffers& b, const CurveDesc& cd, std::uint32_t index,
                                              Emit&& emit) {
  // Embree's round linear curves already have spheres at both ends and at the
  // joints (given the neighbour flags); they cannot be drawn open.
  if (b.style != CurveStyle::Round || b.segmentCount() == 0 || b.basis == CurveBasis::Linear) return;
  const std::size_t m = b.segmentCount();
  const SegmentPoint s0 = evaluateSegment(b, 0, 0.0);
  const SegmentPoint s1 = evaluateSegment(b, m - 1, 1.0);
  const Vec3 t0 = safeNormalize(s0.d1), t1 = safeNormalize(s1.d1);
  const double tol = 1e-6 * (maxAbs(s0.p) + b.maxRadius);
  const bool closed = glm::length(s0.p - s1.p) <= tol && glm::dot(t0, t1) > 0.9999;
  auto add = [&](const SegmentPoint& s, int facing, const Vec3& tangent, double param) {
    if (!(s.r > 0.0)) return;
    AuxSphere a;
    a.facing = static_cast<std::int8_t>(facing);
    a.tangent = glm::vec3(tangent);
    a.curveIndex = index;
    a.param = param;
    a.material = cd.material;
    emit(xyzr(s.p, s.r), a);
  };
  // Swept circles end in open rims: hemispheres facing out along the end tangents.
  if (cd.endCaps && !closed) {
    add(s0, -1, t0, b.segmentRange.front().t0);
    add(s1, +1, t1, b.segmentRange.back().t1);
  }
  // At a kink the circles of the two segments are tilted against each other and
  // leave a wedge open on the outside of the bend: a sphere fills it exactly.
  for (std::size_t s = 0; s + 1 < m; ++s) {
    const SegmentPoint a = evaluateSegment(b, s, 1.0);
    const SegmentPoint c = evaluateSegment(b, s + 1, 0.0);
    if (glm::length(a.p - c.p) > tol) continue;
    const Vec3 ta = safeNormalize(a.d1), tc = safeNormalize(c.d1);
    if (glm::dot(ta, tc) > std::cos(1e-3)) continue;
    SegmentPoint joint = a;
    joint.r = std::max(a.r, c.r);
    add(joint, 0, safeNormalize(ta + tc), b.segmentRange[s].t1);
  }
}

void EmbreeTraceableScene::addCurveSpheres(const SceneDesc& desc) {
  // Each curve's spheres are found on its own (in parallel; staged curves' already were),
  // counted first and then written straight to their places in curve order.
  const std::size_t n = m_curves.size();
  std::vector<std::uint32_t> count(n, 0);
  parallelFor(n, [&](std::size_t i) {
    if (staged(i).staged) {
      count[i] = m_curveInfo[i].chords ? 0 : staged(i).spheres;
    } else {
      forEachCurveSphere(*m_curves[i], desc.curves[i], static_cast<std::uint32_t>(i),
                         [&](const glm::vec4&, const AuxSphere&) { ++count[i]; });
    }
  });
  std::vector<std::size_t> first(n);
  std::size_t total = m_aux.size();
  for (std::size_t i = 0; i < n; ++i) {
    first[i] = total;
    total += count[i];
  }
  m_aux.records.resize(total);
  m_aux.vertices.resize(total);
  parallelFor(n, [&](std::size_t i) {
    std::size_t at = first[i];
    auto put = [&](const glm::vec4& v, const AuxSphere& a) {
      m_aux.vertices[at] = v;
      m_aux.records[at] = a;
      ++at;
    };
    if (const StagedCurve& sc = staged(i); sc.staged) {
      if (m_curveInfo[i].chords) return;  // the chain's own spheres close it
      const AuxSphereSet& spheres = m_staged[i / m_blockSize].spheres;
      for (std::uint32_t k = sc.sphere; k < sc.sphere + sc.spheres; ++k) put(spheres.vertices[k], spheres.records[k]);
    } else {
      forEachCurveSphere(*m_curves[i], desc.curves[i], static_cast<std::uint32_t>(i), put);
    }
  });
  for (StagedBlock& block : m_staged) block.spheres = AuxSphereSet();
  // The staged copies go back to the system before the merged geometries are allocated
  // (commitCurveGroups): 10^6 strands peak 100 MiB lower while building, for 33 ms (5 ms
  // at 10^5).
  malloc_trim(0);
}

void EmbreeTraceableScene::addOverlays(const SceneDesc& desc) {
  OverlayGeometry og;
  for (std::size_t i = 0; i < desc.curves.size(); ++i) {
    // Staged curves have no overlay (that is what keeps them plain).
    if (m_curves[i]) appendOverlay(desc.curves[i], static_cast<std::uint32_t>(i), m_curves[i]->maxRadius, og);
  }
  auto addSphere = [&](const Vec3& c, double r, std::uint32_t curve, double param, int material) {
    AuxSphere a;
    a.curveIndex = curve;
    a.param = param;
    a.material = material;
    a.overlay = true;
    m_aux.push_back(xyzr(c, r), a);
  };
  for (const OverlaySphere& s : og.spheres) addSphere(s.center, s.radius, s.curveIndex, s.param, s.material);
  for (const OverlayChain& ch : og.chains) {
    const auto base = static_cast<std::uint32_t>(m_lines.vertices.size());
    for (const Vec3& p : ch.points) m_lines.vertices.push_back(xyzr(p, ch.radius));
    const std::size_t n = ch.points.size() - 1;
    for (std::size_t k = 0; k < n; ++k) {
      m_lines.indices.push_back(base + static_cast<std::uint32_t>(k));
      std::uint8_t f = 0;
      if (k > 0) f |= kNeighborLeft;
      if (k + 1 < n) f |= kNeighborRight;
      m_lines.flags.push_back(f);
      m_lines.records.push_back({ch.curveIndex, ch.params[k], ch.params[k + 1], ch.material});
    }
  }
  for (const OverlayCone& c : og.cones) {
    m_cones.indices.push_back(static_cast<std::uint32_t>(m_cones.vertices.size()));
    m_cones.vertices.push_back(xyzr(c.base, c.baseRadius));
    m_cones.vertices.push_back(xyzr(c.tip, 0.0));
    m_cones.flags.push_back(0);  // no neighbours: both ends closed by discs
    m_cones.records.push_back({c.curveIndex, c.param, c.param, c.material});
  }
}

void EmbreeTraceableScene::addObjects(const SceneDesc& desc) {
  for (std::size_t i = 0; i < desc.objects.size(); ++i) {
    const ObjectDesc& o = desc.objects[i];
    const ObjectPrim prim{static_cast<std::uint32_t>(i), o.material};
    switch (o.type) {
      case ObjectDesc::Type::Sphere:
        if (!(o.radius > 0.0) || !std::isfinite(o.radius)) {
          throw std::invalid_argument(objectLabel(o, i) + ": sphere radius must be > 0, got " +
                                      std::to_string(o.radius));
        }
        m_sphereVertices.push_back(xyzr(o.center, o.radius));
        m_spherePrims.push_back(prim);
        break;
      case ObjectDesc::Type::Quad: {
        if (!(glm::length(glm::cross(o.edge1, o.edge2)) > 0.0)) {
          throw std::invalid_argument(objectLabel(o, i) + ": quad edges are parallel or zero");
        }
        const auto base = static_cast<std::uint32_t>(m_quadVertices.size());
        for (const Vec3& p : {o.corner, o.corner + o.edge1, o.corner + o.edge1 + o.edge2, o.corner + o.edge2}) {
          m_quadVertices.push_back(xyzr(p, 0.0));
        }
        m_quadIndices.push_back({base, base + 1, base + 2, base + 3});
        m_quadPrims.push_back(prim);
        break;
      }
      case ObjectDesc::Type::Mesh: {
        MeshData mesh;
        mesh.prim = prim;
        for (const Vec3& p : o.vertices) mesh.vertices.push_back(xyzr(p, 0.0));
        for (std::size_t t = 0; t < o.triangles.size(); ++t) {
          for (std::uint32_t v : o.triangles[t]) {
            if (v >= o.vertices.size()) {
              throw std::invalid_argument(objectLabel(o, i) + ": triangle " + std::to_string(t) +
                                          " uses vertex " + std::to_string(v) + " of " +
                                          std::to_string(o.vertices.size()));
            }
          }
        }
        mesh.triangles = o.triangles;
        if (!mesh.triangles.empty()) m_meshes.push_back(std::move(mesh));
        break;
      }
    }
  }
}

std::uint32_t EmbreeTraceableScene::attach(RTCGeometry g, GeomKind kind, std::uint32_t index,
                                           std::int32_t instance) {
  rtcCommitGeometry(g);
  MotionInstance* mi = instance < 0 ? nullptr : m_instances[static_cast<std::size_t>(instance)].get();
  std::vector<GeomInfo>& table = mi ? mi->geoms : m_geoms;
  const auto id = static_cast<std::uint32_t>(table.size());
  rtcAttachGeometryByID(mi ? mi->scene.get() : m_scene.get(), g, id);
  table.push_back({kind, index});
  return id;
}

void EmbreeTraceableScene::attachAuxSpheres(AuxSphereSet& spheres, std::int32_t instance) {
  GeometryRef g(rtcNewGeometry(m_device.get(), RTC_GEOMETRY_TYPE_SPHERE_POINT));
  rtcSetSharedGeometryBuffer(g.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, spheres.vertices.data(), 0,
                             sizeof(glm::vec4), spheres.vertices.size());
  rtcSetGeometryUserData(g.get(), &spheres);
  rtcSetGeometryIntersectFilterFunction(g.get(), &EmbreeTraceableScene::auxSphereFilter);
  rtcSetGeometryOccludedFilterFunction(g.get(), &EmbreeTraceableScene::auxSphereFilter);
  attach(g.get(), GeomKind::AuxSpheres, 0, instance);
}

void EmbreeTraceableScene::commitGeometries() {
  RTCDevice dev = m_device.get();
  constexpr unsigned vec4Size = sizeof(glm::vec4);
  commitCurveGroups();
  if (!m_aux.empty()) attachAuxSpheres(m_aux);
  for (auto [set, type, kind] : {std::tuple{&m_lines, RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE, GeomKind::OverlayLines},
                                 std::tuple{&m_cones, RTC_GEOMETRY_TYPE_CONE_LINEAR_CURVE, GeomKind::OverlayCones}}) {
    if (set->indices.empty()) continue;
    GeometryRef g(rtcNewGeometry(dev, type));
    rtcSetSharedGeometryBuffer(g.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, set->vertices.data(), 0,
                               vec4Size, set->vertices.size());
    rtcSetSharedGeometryBuffer(g.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT, set->indices.data(), 0,
                               sizeof(std::uint32_t), set->indices.size());
    rtcSetSharedGeometryBuffer(g.get(), RTC_BUFFER_TYPE_FLAGS, 0, RTC_FORMAT_UCHAR, set->flags.data(), 0, 1,
                               set->flags.size());
    attach(g.get(), kind, 0);
  }
  if (!m_sphereVertices.empty()) {
    GeometryRef g(rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_SPHERE_POINT));
    rtcSetSharedGeometryBuffer(g.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, m_sphereVertices.data(), 0,
                               vec4Size, m_sphereVertices.size());
    attach(g.get(), GeomKind::ObjectSpheres, 0);
  }
  if (!m_quadIndices.empty()) {
    GeometryRef g(rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_QUAD));
    rtcSetSharedGeometryBuffer(g.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, m_quadVertices.data(), 0,
                               vec4Size, m_quadVertices.size());
    rtcSetSharedGeometryBuffer(g.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4, m_quadIndices.data(), 0,
                               sizeof(m_quadIndices[0]), m_quadIndices.size());
    attach(g.get(), GeomKind::Quads, 0);
  }
  for (std::size_t i = 0; i < m_meshes.size(); ++i) {
    MeshData& mesh = m_meshes[i];
    GeometryRef g(rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE));
    rtcSetSharedGeometryBuffer(g.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, mesh.vertices.data(), 0,
                               vec4Size, mesh.vertices.size());
    rtcSetSharedGeometryBuffer(g.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, mesh.triangles.data(), 0,
                               sizeof(mesh.triangles[0]), mesh.triangles.size());
    attach(g.get(), GeomKind::Mesh, static_cast<std::uint32_t>(i));
  }
  m_errors.throwIfError("creating the geometries");
}

void EmbreeTraceableScene::commitCurveGroups() {
  RTCDevice dev = m_device.get();
  constexpr unsigned vec4Size = sizeof(glm::vec4);
  auto bindBuffers = [&](RTCGeometry g, const CurveBuffers& b) {
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, b.vertices.data(), 0, vec4Size,
                               b.vertices.size());
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT, b.indices.data(), 0,
                               sizeof(std::uint32_t), b.indices.size());
    if (!b.tangents.empty()) {
      rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_TANGENT, 0, RTC_FORMAT_FLOAT4, b.tangents.data(), 0, vec4Size,
                                 b.tangents.size());
    }
    if (!b.normals.empty()) {
      rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_NORMAL, 0, RTC_FORMAT_FLOAT3, b.normals.data(), 0, vec4Size,
                                 b.normals.size());
    }
    if (!b.flags.empty()) {
      rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_FLAGS, 0, RTC_FORMAT_UCHAR, b.flags.data(), 0, 1,
                                 b.flags.size());
    }
  };
  // Static curves are appended to their group in curve order, so the buffers (and the
  // image) do not depend on the thread count; a moving curve keeps a geometry of its own,
  // since Embree's time steps belong to a whole geometry, unless it shares its motion with
  // others: those are grouped as static curves are, per motion instance.
  std::map<std::tuple<std::int32_t, CurveBasis, CurveStyle, int, bool>, std::size_t> groupOf;
  // Where each static curve goes: its group and its first vertex and segment there.
  struct Slot {
    bool used = false;
    std::size_t group = 0, vertex = 0, segment = 0;
  };
  // How much of each kind a group holds; a basis and style fix which per-vertex and
  // per-segment arrays a curve has, so all curves of a group have the same ones.
  struct GroupSize {
    std::size_t vertices = 0, segments = 0;
    bool tangents = false, normals = false, flags = false;
  };
  // What curve i contributes: a range of the arrays of its traced buffers, or of its
  // staged block's part (lowerCurves), with the radius bounds and flat rate that go with it.
  struct Source {
    const CurveBuffers* b = nullptr;
    std::size_t vertex = 0, vertices = 0, segment = 0, segments = 0;
    int rate = 0;
  };
  auto sourceOf = [&](std::size_t i) {
    Source src;
    if (const StagedCurve& sc = staged(i); sc.staged) {
      if (sc.segments == 0) return src;
      const StagedBlock& block = m_staged[i / m_blockSize];
      const StagedPart& part = block.parts[sc.part];
      src = {&part.buffers, sc.vertex, sc.vertices, sc.segment, sc.segments, part.rate};
      return src;
    }
    const CurveBuffers& b = tracedCurve(i);
    const CurveInfo& info = m_curveInfo[i];
    src = {&b, 0, b.vertices.size(), 0, b.segmentCount(), 0};
    if (b.style == CurveStyle::Flat) src.rate = &b == m_curves[i].get() ? info.tessellationRate : info.drawnRate;
    return src;
  };
  std::vector<Slot> slots(m_curves.size());
  std::vector<GroupSize> sizes;
  for (std::size_t i = 0; i < m_curves.size(); ++i) {
    const Source src = sourceOf(i);
    if (src.segments == 0) continue;
    const CurveBuffers& b = *src.b;
    const CurveInfo& info = m_curveInfo[i];
    const int rate = src.rate;
    if (info.moving >= 0) {
      MovingPart& part = *m_moving[static_cast<std::size_t>(info.moving)];
      part.curve = b;
      GeometryRef g(rtcNewGeometry(dev, curveGeometryType(b.basis, b.style)));
      bindBuffers(g.get(), part.curve);
      bindMovingCurve(g.get(), i);
      if (b.style == CurveStyle::Flat) rtcSetGeometryTessellationRate(g.get(), static_cast<float>(rate));
      attach(g.get(), GeomKind::Curve, static_cast<std::uint32_t>(i));
      m_geoms.back().part = info.moving;
      ++m_movingCurveCount;
      m_errors.throwIfError("creating a moving curve geometry");
      continue;
    }
    const auto [it, fresh] = groupOf.try_emplace({info.instance, b.basis, b.style, rate, info.chords}, m_groups.size());
    if (fresh) {
      CurveGroup& g = m_groups.emplace_back();
      g.instance = info.instance;
      g.chords = info.chords;
      g.drawn.basis = b.basis;
      g.drawn.style = b.style;
      g.drawn.minRadius = b.minRadius;
      g.tessellationRate = rate;
      sizes.push_back({0, 0, !b.tangents.empty(), !b.normals.empty(), !b.flags.empty()});
    }
    const std::size_t gi = it->second;
    GroupSize& size = sizes[gi];
    CT_CHECK(size.tangents == !b.tangents.empty() && size.normals == !b.normals.empty() &&
             size.flags == !b.flags.empty());
    slots[i] = {true, gi, size.vertices, size.segments};
    size.vertices += src.vertices;
    size.segments += src.segments;
    CurveBuffers& d = m_groups[gi].drawn;
    d.minRadius = std::min(d.minRadius, b.minRadius);
    d.maxRadius = std::max(d.maxRadius, b.maxRadius);
  }
  for (std::size_t gi = 0; gi < m_groups.size(); ++gi) {
    const GroupSize& size = sizes[gi];
    CurveGroup& g = m_groups[gi];
    CurveBuffers& d = g.drawn;
    d.vertices.resize(size.vertices);
    d.tangents.resize(size.tangents ? size.vertices : 0);
    d.normals.resize(size.normals ? size.vertices : 0);
    d.indices.resize(size.segments);
    d.flags.resize(size.flags ? size.segments : 0);
    d.segmentRange.resize(size.segments);
    g.curveOf.resize(size.segments);
  }
  // Every curve has its own slots: the copies are independent.
  parallelFor(m_curves.size(), [&](std::size_t i) {
    const Slot& at = slots[i];
    if (!at.used) return;
    const Source src = sourceOf(i);
    const CurveBuffers& b = *src.b;
    CurveGroup& g = m_groups[at.group];
    CurveBuffers& d = g.drawn;
    auto copyRange = [](const auto& from, std::size_t first, std::size_t count, auto& to, std::size_t at) {
      if (from.empty()) return;
      std::copy_n(from.begin() + static_cast<std::ptrdiff_t>(first), count, to.begin() + static_cast<std::ptrdiff_t>(at));
    };
    copyRange(b.vertices, src.vertex, src.vertices, d.vertices, at.vertex);
    copyRange(b.tangents, src.vertex, src.vertices, d.tangents, at.vertex);
    copyRange(b.normals, src.vertex, src.vertices, d.normals, at.vertex);
    const auto segment = static_cast<std::ptrdiff_t>(at.segment);
    const auto shift = static_cast<std::uint32_t>(at.vertex) - static_cast<std::uint32_t>(src.vertex);
    std::transform(b.indices.begin() + static_cast<std::ptrdiff_t>(src.segment),
                   b.indices.begin() + static_cast<std::ptrdiff_t>(src.segment + src.segments),
                   d.indices.begin() + segment, [shift](std::uint32_t first) { return first + shift; });
    copyRange(b.flags, src.segment, src.segments, d.flags, at.segment);
    copyRange(b.segmentRange, src.segment, src.segments, d.segmentRange, at.segment);
    std::fill_n(g.curveOf.begin() + segment, src.segments, static_cast<std::uint32_t>(i));
  });
  for (std::size_t gi = 0; gi < m_groups.size(); ++gi) {
    CurveGroup& group = m_groups[gi];
    if (group.chords) {
      makeChords(group);
      GeometryRef g(rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE));
      rtcSetSharedGeometryBuffer(g.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, group.chordVertices.data(), 0,
                                 vec4Size, group.chordVertices.size());
      rtcSetSharedGeometryBuffer(g.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT, group.chordIndices.data(), 0,
                                 sizeof(std::uint32_t), group.chordIndices.size());
      rtcSetSharedGeometryBuffer(g.get(), RTC_BUFFER_TYPE_FLAGS, 0, RTC_FORMAT_UCHAR, group.chordFlags.data(), 0, 1,
                                 group.chordFlags.size());
      attach(g.get(), GeomKind::CurveChords, static_cast<std::uint32_t>(gi), group.instance);
      m_stats.chords += group.chordIndices.size();
      m_stats.chordPieces += group.drawn.segmentCount();
      m_errors.throwIfError("creating a chord geometry");
      continue;
    }
    GeometryRef g(rtcNewGeometry(dev, curveGeometryType(group.drawn.basis, group.drawn.style)));
    bindBuffers(g.get(), group.drawn);
    if (group.drawn.style == CurveStyle::Flat) {
      rtcSetGeometryTessellationRate(g.get(), static_cast<float>(group.tessellationRate));
    }
    attach(g.get(), GeomKind::CurveGroup, static_cast<std::uint32_t>(gi), group.instance);
    m_errors.throwIfError("creating a curve geometry");
  }
}

void EmbreeTraceableScene::makeChords(CurveGroup& group) {
  const CurveBuffers& d = group.drawn;
  const std::size_t m = d.segmentCount();
  // Per piece: its chord count and whether it starts a chain (a new curve, or a gap).
  std::vector<std::uint8_t> count(m), starts(m);
  parallelFor(m, [&](std::size_t s) {
    const std::array<glm::dvec4, 4> bz = segmentBezier(d, s);
    const int n = chordCount(bz, allowedChordDeviation(bz, m_chordRule));
    CT_CHECK(n > 0 && "lowerCurves chose chords only for curves whose pieces all have them");
    count[s] = static_cast<std::uint8_t>(n);
    bool joined = s > 0 && group.curveOf[s - 1] == group.curveOf[s];
    if (joined) {
      const glm::dvec4 end = segmentBezier(d, s - 1)[3];
      joined = glm::length(glm::dvec3(end) - glm::dvec3(bz[0])) <= 1e-6 * (maxAbs(Vec3(bz[0])) + bz[0].w);
    }
    starts[s] = !joined;
  });
  group.chordFirst.resize(m + 1);
  std::vector<std::uint32_t> vertexFirst(m);
  std::size_t chords = 0, vertices = 0;
  for (std::size_t s = 0; s < m; ++s) {
    group.chordFirst[s] = static_cast<std::uint32_t>(chords);
    vertexFirst[s] = static_cast<std::uint32_t>(vertices);
    chords += count[s];
    vertices += count[s] + starts[s];
  }
  group.chordFirst[m] = static_cast<std::uint32_t>(chords);
  if (chords > std::numeric_limits<std::uint32_t>::max() / 2) {
    throw std::runtime_error("geometry.chord_tolerance: " + std::to_string(chords) +
                             " chords are more than one Embree geometry holds; raise the tolerance");
  }
  group.chordVertices.resize(vertices);
  group.chordIndices.resize(chords);
  group.chordFlags.resize(chords);
  group.chordPiece.resize(chords);
  // A chain's vertices are consecutive: Embree reads a joint's neighbour vertex next to it.
  parallelFor(m, [&](std::size_t s) {
    const std::array<glm::dvec4, 4> bz = segmentBezier(d, s);
    const int n = count[s];
    std::uint32_t chainAt = vertexFirst[s];  // the vertex this piece's first chord starts from
    if (starts[s]) {
      group.chordVertices[chainAt] = glm::vec4(bz[0]);
    } else {
      --chainAt;  // the previous piece's last vertex
    }
    const bool endsChain = s + 1 == m || starts[s + 1];
    for (int k = 0; k < n; ++k) {
      const std::size_t c = group.chordFirst[s] + static_cast<std::size_t>(k);
      group.chordIndices[c] = chainAt + static_cast<std::uint32_t>(k);
      const SegmentPoint end = evaluateBezierSegment(bz, static_cast<double>(k + 1) / n);
      group.chordVertices[chainAt + k + 1] = glm::vec4(glm::vec3(end.p), static_cast<float>(end.r));
      const bool left = !(starts[s] && k == 0), right = !(endsChain && k + 1 == n);
      group.chordFlags[c] = static_cast<std::uint8_t>((left ? kNeighborLeft : 0) | (right ? kNeighborRight : 0));
      group.chordPiece[c] = static_cast<std::uint32_t>(s);
    }
  });
}

void EmbreeTraceableScene::auxSphereFilter(const RTCFilterFunctionNArguments* args) {
  // In a motion instance's scene Embree passes the ray in that scene's (local) frame, the
  // frame of the spheres.
  const auto& spheres = *static_cast<const AuxSphereSet*>(args->geometryUserPtr);
  const unsigned n = args->N;
  for (unsigned i = 0; i < n; ++i) {
    if (args->valid[i] != -1) continue;
    const std::uint32_t k = RTCHitN_primID(args->hit, n, i);
    const AuxSphere& s = spheres.records[k];
    if (s.facing == 0) continue;
    const Vec3 o(RTCRayN_org_x(args->ray, n, i), RTCRayN_org_y(args->ray, n, i), RTCRayN_org_z(args->ray, n, i));
    const Vec3 d(RTCRayN_dir_x(args->ray, n, i), RTCRayN_dir_y(args->ray, n, i), RTCRayN_dir_z(args->ray, n, i));
    const Vec3 x = o + static_cast<double>(RTCRayN_tfar(args->ray, n, i)) * d;
    // End caps are hemispheres: the half inside the tube is not a surface.
    if (glm::dot(x - Vec3(spheres.vertices[k]), s.axis()) < 0.0) args->valid[i] = 0;
  }
}

}  // namespace ct
