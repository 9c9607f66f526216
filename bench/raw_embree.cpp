#include "bench/raw_embree.h"

#include "curves/check.h"
#include "geometry/flat_tessellation.h"
#include "render/camera.h"
#include "render/filter.h"
#include "render/sampler.h"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <limits>
#include <map>
#include <stdexcept>
#include <utility>

namespace ct::bench {

double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double workCpuSeconds(int threads) {
  if (threads != 1) return processCpuSeconds();
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

RTCGeometryType geometryType(CurveBasis basis, CurveStyle style) {
  const bool flat = style == CurveStyle::Flat;
  switch (basis) {
    case CurveBasis::Bezier: return flat ? RTC_GEOMETRY_TYPE_FLAT_BEZIER_CURVE : RTC_GEOMETRY_TYPE_ROUND_BEZIER_CURVE;
    case CurveBasis::BSpline: return flat ? RTC_GEOMETRY_TYPE_FLAT_BSPLINE_CURVE : RTC_GEOMETRY_TYPE_ROUND_BSPLINE_CURVE;
    case CurveBasis::CatmullRom:
      return flat ? RTC_GEOMETRY_TYPE_FLAT_CATMULL_ROM_CURVE : RTC_GEOMETRY_TYPE_ROUND_CATMULL_ROM_CURVE;
    case CurveBasis::Linear: return flat ? RTC_GEOMETRY_TYPE_FLAT_LINEAR_CURVE : RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE;
    case CurveBasis::Hermite: break;
  }
  throw std::invalid_argument("raw Embree limit: Hermite curves are not supported");
}

/// Segment s of b split into k equal pieces (k = 1: the segment's own Bezier form).
void appendUniformPieces(const CurveBuffers& b, std::size_t s, int k, std::vector<glm::vec4>& v,
                         std::vector<std::uint32_t>& idx) {
  const std::array<glm::dvec4, 4> bz = segmentBezier(b, s);
  for (int j = 0; j < k; ++j) {
    const auto piece = bezierPiece(bz, static_cast<double>(j) / k, static_cast<double>(j + 1) / k);
    idx.push_back(static_cast<std::uint32_t>(v.size()));
    for (const glm::dvec4& q : piece) v.emplace_back(glm::vec4(q));
  }
}

/// Chords per segment for the _tNN variants, written out here (not chords.h): the chords of a
/// cubic deviate from it by at most h^2/8 max|p''|, |p''| <= 6 max |second differences|.
int polylineChords(const std::array<glm::dvec4, 4>& bz, double tol) {
  const auto xyz = [](const glm::dvec4& q) { return glm::dvec3(q); };
  const double d2 = 6.0 * std::max(glm::length(xyz(bz[0]) - 2.0 * xyz(bz[1]) + xyz(bz[2])),
                                   glm::length(xyz(bz[1]) - 2.0 * xyz(bz[2]) + xyz(bz[3])));
  const double rmax = std::max(std::max(bz[0].w, bz[1].w), std::max(bz[2].w, bz[3].w));
  return std::clamp(static_cast<int>(std::ceil(std::sqrt(d2 / (8.0 * tol * rmax)))), 1, 64);
}

/// Bezier piece bz as n equal-parameter chords appended to a chain (a new chain when it is the
/// curve's first piece), with the neighbour flags of round linear curves.
void appendPolyline(const std::array<glm::dvec4, 4>& bz, int n, bool firstOfCurve, bool lastOfCurve,
                    std::vector<glm::vec4>& v, std::vector<std::uint32_t>& idx, std::vector<std::uint8_t>& flags) {
  const auto at = [&](double t) {
    const double a = 1.0 - t;
    return a * a * a * bz[0] + 3.0 * a * a * t * bz[1] + 3.0 * a * t * t * bz[2] + t * t * t * bz[3];
  };
  if (firstOfCurve) v.emplace_back(glm::vec4(bz[0]));
  for (int j = 0; j < n; ++j) {
    idx.push_back(static_cast<std::uint32_t>(v.size() - 1));
    const bool left = !(firstOfCurve && j == 0), right = !(lastOfCurve && j == n - 1);
    flags.push_back(static_cast<std::uint8_t>((left ? kNeighborLeft : 0) | (right ? kNeighborRight : 0)));
    v.emplace_back(glm::vec4(at(static_cast<double>(j + 1) / n)));
  }
}

/// Buffers of one Embree geometry.
struct Group {
  CurveBasis basis = CurveBasis::Bezier;
  CurveStyle style = CurveStyle::Round;
  int rate = 1;
  std::vector<glm::vec4> vertices;
  std::vector<std::uint32_t> indices;
  std::vector<std::uint8_t> flags;
};

Group makeGroup(CurveBasis basis, CurveStyle style) {
  Group g;
  g.basis = basis;
  g.style = style;
  return g;
}

}  // namespace

CameraRays makeCameraRays(const SceneDesc& desc) {
  const FilmDesc& fd = desc.film;
  CT_CHECK(fd.width % 4 == 0 && fd.height % 4 == 0);
  const Camera camera(desc.camera, fd.width, fd.height);
  const PixelFilter2D filter(fd.filter, fd.filterRadius);
  CameraRays r;
  r.width = fd.width;
  r.height = fd.height;
  r.spp = fd.spp;
  const std::size_t n = static_cast<std::size_t>(fd.width) * fd.height * fd.spp;
  for (auto* v : {&r.ox, &r.oy, &r.oz, &r.dx, &r.dy, &r.dz}) v->resize(n);
  r.pixel.resize(n);
  const int bx = fd.width / 4, by = fd.height / 4;
  tbb::parallel_for(0, bx * by, [&](int block) {
    const int x0 = (block % bx) * 4, y0 = (block / bx) * 4;
    std::size_t i = static_cast<std::size_t>(block) * 16 * fd.spp;
    for (int s = 0; s < fd.spp; ++s) {
      for (int k = 0; k < 16; ++k, ++i) {
        const int x = x0 + k % 4, y = y0 + k / 4;
        // Exactly the renderer's sequence (renderer.cpp): filter offset, then lens sample.
        PixelSampler sampler(fd.seed, x, y, s);
        float weight = 0.0f;
        const glm::vec2 offset = filter.sample(sampler.next2D(), weight);
        const glm::vec2 lens = sampler.next2D();
        const Ray ray = camera.generateRay({x + 0.5 + offset.x, y + 0.5 + offset.y}, lens);
        r.ox[i] = ray.origin.x;
        r.oy[i] = ray.origin.y;
        r.oz[i] = ray.origin.z;
        r.dx[i] = ray.direction.x;
        r.dy[i] = ray.direction.y;
        r.dz[i] = ray.direction.z;
        r.pixel[i] = static_cast<std::uint32_t>(y * fd.width + x);
      }
    }
  });
  return r;
}

struct RawScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<Group> groups;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

RawScene::RawScene(const std::vector<const CurveBuffers*>& curves, const RawVariant& variant, const CameraDesc& camera,
                   int imageHeight, int threads)
    : m_impl(std::make_unique<Impl>()) {
  const std::string config = "verbose=0" + (threads > 0 ? ",threads=" + std::to_string(threads) : std::string());
  m_impl->device = rtcNewDevice(config.c_str());
  if (!m_impl->device) throw std::runtime_error("raw Embree limit: rtcNewDevice failed");
  const auto t0 = std::chrono::steady_clock::now();
  // Lower each curve to the representation asked for, then group (or not).
  std::map<std::pair<int, int>, std::size_t> groupOf;  // (basis, style) -> group, when merged
  auto groupFor = [&](CurveBasis basis, CurveStyle style) -> Group& {
    if (variant.merged) {
      const auto key = std::make_pair(static_cast<int>(basis), static_cast<int>(style));
      auto it = groupOf.find(key);
      if (it == groupOf.end()) {
        it = groupOf.emplace(key, m_impl->groups.size()).first;
        m_impl->groups.push_back(makeGroup(basis, style));
      }
      return m_impl->groups[it->second];
    }
    m_impl->groups.push_back(makeGroup(basis, style));
    return m_impl->groups.back();
  };
  if (!variant.merged) m_impl->groups.reserve(curves.size());
  for (const CurveBuffers* c : curves) {
    const CurveBuffers* b = c;
    CurveBuffers split;
    if (variant.adaptive.enabled) {
      split = splitForTracing(*c, variant.adaptive);
      if (split.segmentCount() > 0) b = &split;
    }
    const bool linear = variant.linearTolerance > 0.0 && b->style == CurveStyle::Round && b->basis != CurveBasis::Linear;
    const bool chords = variant.chords.tolerance > 0.0 && curveChordCount(*b, variant.chords) > 0;
    if (linear || chords) {
      Group& g = groupFor(CurveBasis::Linear, CurveStyle::Round);
      for (std::size_t s = 0; s < b->segmentCount(); ++s) {
        const std::array<glm::dvec4, 4> bz = segmentBezier(*b, s);
        const int n = chords ? chordCount(bz, allowedChordDeviation(bz, variant.chords))
                             : polylineChords(bz, variant.linearTolerance);
        appendPolyline(bz, n, s == 0, s + 1 == b->segmentCount(), g.vertices, g.indices, g.flags);
      }
      continue;
    }
    const bool uniform = variant.uniformPieces > 1 && b->basis != CurveBasis::Linear;
    const CurveBasis basis = uniform ? CurveBasis::Bezier : b->basis;
    Group& g = groupFor(basis, b->style);
    if (b->style == CurveStyle::Flat) {
      g.rate = std::max(g.rate, flatTessellationRate(*b, camera, imageHeight));
      if (uniform) g.rate = std::max(1, (g.rate + variant.uniformPieces - 1) / variant.uniformPieces);
    }
    if (uniform) {
      for (std::size_t s = 0; s < b->segmentCount(); ++s) appendUniformPieces(*b, s, variant.uniformPieces, g.vertices, g.indices);
    } else {
      const auto base = static_cast<std::uint32_t>(g.vertices.size());
      g.vertices.insert(g.vertices.end(), b->vertices.begin(), b->vertices.end());
      for (std::uint32_t i : b->indices) g.indices.push_back(base + i);
      g.flags.insert(g.flags.end(), b->flags.begin(), b->flags.end());
    }
  }
  m_impl->scene = rtcNewScene(m_impl->device);
  rtcSetSceneFlags(m_impl->scene, static_cast<RTCSceneFlags>(variant.sceneFlags));
  rtcSetSceneBuildQuality(m_impl->scene, static_cast<RTCBuildQuality>(variant.quality));
  for (Group& g : m_impl->groups) {
    RTCGeometry geom = rtcNewGeometry(m_impl->device, geometryType(g.basis, g.style));
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, g.vertices.data(), 0,
                               sizeof(glm::vec4), g.vertices.size());
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT, g.indices.data(), 0,
                               sizeof(std::uint32_t), g.indices.size());
    if (g.basis == CurveBasis::Linear && !g.flags.empty()) {
      rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_FLAGS, 0, RTC_FORMAT_UCHAR, g.flags.data(), 0, 1, g.flags.size());
    }
    if (g.style == CurveStyle::Flat) rtcSetGeometryTessellationRate(geom, static_cast<float>(g.rate));
    rtcCommitGeometry(geom);
    rtcAttachGeometry(m_impl->scene, geom);
    rtcReleaseGeometry(geom);
    m_primitives += g.indices.size();
    m_bufferBytes += g.vertices.size() * sizeof(glm::vec4) + g.indices.size() * 4 + g.flags.size();
  }
  rtcCommitScene(m_impl->scene);
  if (rtcGetDeviceError(m_impl->device) != RTC_ERROR_NONE) throw std::runtime_error("raw Embree limit: build failed");
  m_buildSeconds = secondsSince(t0);
}

RawScene::~RawScene() = default;

namespace {

template <int N, class RayHitN>
void fillPacket(const CameraRays& r, std::size_t first, RayHitN& rh) {
  for (int k = 0; k < N; ++k) {
    const std::size_t i = first + static_cast<std::size_t>(k);
    rh.ray.org_x[k] = r.ox[i];
    rh.ray.org_y[k] = r.oy[i];
    rh.ray.org_z[k] = r.oz[i];
    rh.ray.dir_x[k] = r.dx[i];
    rh.ray.dir_y[k] = r.dy[i];
    rh.ray.dir_z[k] = r.dz[i];
    rh.ray.tnear[k] = 0.0f;
    rh.ray.tfar[k] = std::numeric_limits<float>::infinity();
    rh.ray.time[k] = 0.0f;
    rh.ray.mask[k] = 0xFFFFFFFFu;
    rh.ray.id[k] = 0;
    rh.ray.flags[k] = 0;
    rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
  }
}

/// Times `groups(begin, end, hit)` over the 16-ray groups of `rays` (one 4x4 pixel block at
/// one sample index each), on `threads` threads, a range [begin, end) of groups at a time;
/// it sets hit[i] for each ray it traces.
template <class Groups>
RawTrace traceGroups(const CameraRays& rays, int threads, const Groups& groups) {
  RawTrace out;
  out.hit.assign(rays.size(), 0);
  const std::size_t blocks = rays.size() / 16;
  std::uint8_t* hit = out.hit.data();
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.initialize();
  const double cpu0 = workCpuSeconds(threads);
  const auto t0 = std::chrono::steady_clock::now();
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 16),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        groups(range.begin(), range.end(), hit);
                      });
  });
  out.seconds = secondsSince(t0);
  out.cpuSeconds = workCpuSeconds(threads) - cpu0;
  for (std::uint8_t h : out.hit) out.hits += h;
  return out;
}

}  // namespace

RawTrace traceScene(const TraceableScene& scene, const CameraRays& r, int threads) {
  return traceGroups(r, threads, [&](std::size_t begin, std::size_t end, std::uint8_t* hit) {
    Ray rays[16];
    SurfaceHit hits[16];
    bool found[16];
    for (std::size_t b = begin; b != end; ++b) {
      const std::size_t first = b * 16;
      for (std::size_t k = 0; k < 16; ++k) {
        const std::size_t i = first + k;
        rays[k].origin = {r.ox[i], r.oy[i], r.oz[i]};
        rays[k].direction = {r.dx[i], r.dy[i], r.dz[i]};
      }
      scene.intersectCoherent(rays, 16, hits, found);
      for (std::size_t k = 0; k < 16; ++k) hit[first + k] = found[k];
    }
  });
}

RawTrace RawScene::trace(const CameraRays& r, int packet, int threads) const {
  RTCScene scene = m_impl->scene;
  return traceGroups(r, threads, [&](std::size_t begin, std::size_t end, std::uint8_t* hit) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    if (packet > 1) ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    for (std::size_t b = begin; b != end; ++b) {
      const std::size_t first = b * 16;
      if (packet == 16) {
        alignas(64) RTCRayHit16 rh;
        alignas(64) int valid[16];
        for (int& v : valid) v = -1;
        fillPacket<16>(r, first, rh);
        rtcIntersect16(valid, scene, &ctx, &rh);
        for (int k = 0; k < 16; ++k) hit[first + k] = rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
      } else if (packet == 8) {
        for (std::size_t half = 0; half < 2; ++half) {
          alignas(32) RTCRayHit8 rh;
          alignas(32) int valid[8];
          for (int& v : valid) v = -1;
          fillPacket<8>(r, first + 8 * half, rh);  // rows 0-1 / 2-3 of the block: 4x2 pixels
          rtcIntersect8(valid, scene, &ctx, &rh);
          for (int k = 0; k < 8; ++k)
            hit[first + 8 * half + k] = rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
        }
      } else {
        for (std::size_t k = 0; k < 16; ++k) {
          const std::size_t i = first + k;
          RTCRayHit rh;
          rh.ray.org_x = r.ox[i];
          rh.ray.org_y = r.oy[i];
          rh.ray.org_z = r.oz[i];
          rh.ray.dir_x = r.dx[i];
          rh.ray.dir_y = r.dy[i];
          rh.ray.dir_z = r.dz[i];
          rh.ray.tnear = 0.0f;
          rh.ray.tfar = std::numeric_limits<float>::infinity();
          rh.ray.time = 0.0f;
          rh.ray.mask = 0xFFFFFFFFu;
          rh.ray.id = 0;
          rh.ray.flags = 0;
          rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
          rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
          rtcIntersect1(scene, &ctx, &rh);
          hit[i] = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
        }
      }
    }
  });
}

}  // namespace ct::bench
