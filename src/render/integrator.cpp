#include "render/integrator.h"

#include "curves/analysis.h"
#include "curves/check.h"
#include "render/colormap.h"
#include "render/path_integrator.h"
#include "render/sampling.h"

#include <glm/geometric.hpp>

#include <cmath>
#include <limits>

namespace ct {

IntegratorContext::IntegratorContext(const SceneDesc& desc, const TraceableScene& scene)
    : m_desc(&desc), m_scene(&scene), m_lights(makeLights(desc.lights)), m_overlay(Bsdf::overlay()) {
  m_materials.reserve(desc.materials.size());
  for (const MaterialDesc& m : desc.materials) m_materials.emplace_back(m);
  if (m_materials.empty()) m_materials.emplace_back(MaterialDesc{});
  for (const auto& l : m_lights) m_hasInfinite = m_hasInfinite || l->isInfinite();
}

const Bsdf& IntegratorContext::material(int index) const {
  if (index < 0) return m_overlay;
  CT_CHECK(static_cast<std::size_t>(index) < m_materials.size());
  return m_materials[static_cast<std::size_t>(index)];
}

glm::vec3 IntegratorContext::cameraMiss(const glm::vec3& dir) const {
  if (m_desc->film.transparent) return glm::vec3(0.0f);
  if (!m_hasInfinite) return glm::vec3(m_desc->background);
  glm::vec3 sum(0.0f);
  for (const auto& l : m_lights) {
    if (l->isInfinite()) sum += l->radianceFrom(dir);
  }
  return sum;
}

bool IntegratorContext::intersectAreaLights(const Ray& ray, float tmax, float& t, glm::vec3& radiance,
                                            int& light) const {
  bool found = false;
  for (std::size_t i = 0; i < m_lights.size(); ++i) {
    float ti = 0.0f;
    glm::vec3 li(0.0f);
    if (m_lights[i]->intersect(ray, tmax, ti, li)) {
      tmax = ti;
      t = ti;
      radiance = li;
      light = static_cast<int>(i);
      found = true;
    }
  }
  return found;
}

ShadingPoint makeShadingPoint(const SurfaceHit& hit, const glm::vec3& rayDir) {
  ShadingPoint sp;
  sp.position = hit.position;
  sp.wo = -glm::normalize(rayDir);
  glm::vec3 ng = hit.geometricNormal;
  if (!(glm::dot(ng, ng) > 0.0f)) ng = sp.wo;  // defensive: no normal reported
  ng = glm::normalize(ng);
  if (glm::dot(ng, sp.wo) < 0.0f) ng = -ng;  // surfaces are two-sided
  glm::vec3 ns = hit.shadingNormal;
  if (!(glm::dot(ns, ns) > 0.0f)) ns = ng;
  ns = glm::normalize(ns);
  if (glm::dot(ns, ng) < 0.0f) ns = -ns;
  if (glm::dot(ns, sp.wo) <= 1e-4f) ns = ng;  // shading normal facing away from the viewer
  sp.ng = ng;
  sp.ns = ns;
  return sp;
}

namespace {

/// Fills the first-hit fields of a sample (alpha, normal, albedo).
void recordFirstHit(const IntegratorContext& ctx, const SurfaceHit& hit, const ShadingPoint& sp, SampleResult& r) {
  r.alpha = 1.0f;
  r.normal = sp.ns;
  const Bsdf& m = ctx.material(hit.material);
  r.albedo = m.isEmissive() ? glm::min(m.emission(), glm::vec3(1.0f)) : m.color();
}

/// The start of an AO or debug sample: false with the miss radiance when the camera ray
/// hits nothing, else its shading point, with the first-hit fields recorded.
bool startAtFirstHit(const IntegratorContext& ctx, const Ray& ray, const SurfaceHit* first,
                     std::uint64_t& rays, SampleResult& r, ShadingPoint& sp) {
  ++rays;
  if (!first) {
    r.radiance = ctx.cameraMiss(glm::normalize(ray.direction));
    return false;
  }
  sp = makeShadingPoint(*first, ray.direction);
  recordFirstHit(ctx, *first, sp, r);
  return true;
}

class AoIntegrator final : public Integrator {
 public:
  explicit AoIntegrator(const IntegratorContext& ctx)
      : m_ctx(ctx), m_distance(static_cast<float>(ctx.desc().integrator.aoDistance)) {}

  SampleResult trace(const Ray& ray, const SurfaceHit* first, PixelSampler& sampler,
                     std::uint64_t& rays) const override {
    SampleResult r;
    ShadingPoint sp;
    if (!startAtFirstHit(m_ctx, ray, first, rays, r, sp)) return r;
    const glm::vec3 wi = glm::normalize(Frame(sp.ns).toWorld(sampleCosineHemisphere(sampler.next2D())));
    // Directions under the geometric surface count as blocked (they would enter the object).
    if (glm::dot(wi, sp.ng) <= 0.0f) return r;
    ++rays;
    const bool blocked = m_ctx.scene().occluded(m_ctx.scene().spawnRay(*first, wi, m_distance));
    r.radiance = glm::vec3(blocked ? 0.0f : 1.0f);
    return r;
  }

 private:
  const IntegratorContext& m_ctx;
  float m_distance;
};

class DebugIntegrator final : public Integrator {
 public:
  explicit DebugIntegrator(const IntegratorContext& ctx) : m_ctx(ctx), m_mode(ctx.desc().integrator.debug) {
    if (m_mode == IntegratorDesc::Debug::Speed || m_mode == IntegratorDesc::Debug::Curvature) {
      m_ranges = computeCurveRanges(ctx.desc());
    }
  }

  SampleResult trace(const Ray& ray, const SurfaceHit* first, PixelSampler&, std::uint64_t& rays) const override {
    SampleResult r;
    ShadingPoint sp;
    if (!startAtFirstHit(m_ctx, ray, first, rays, r, sp)) return r;
    if (m_mode == IntegratorDesc::Debug::Normal) {
      r.radiance = sp.ns * 0.5f + glm::vec3(0.5f);
      return r;
    }
    // A gentle headlight term keeps the tube shape readable without hiding the colour.
    const float shade = 0.6f + 0.4f * std::abs(glm::dot(sp.ns, sp.wo));
    r.radiance = shade * colorOf(*first);
    return r;
  }

 private:
  glm::vec3 colorOf(const SurfaceHit& hit) const {
    if (hit.kind == SurfaceHit::Kind::Object) return glm::vec3(0.5f);
    if (hit.kind == SurfaceHit::Kind::Overlay) return glm::vec3(0.85f);
    const CurveDesc& cd = m_ctx.desc().curves.at(hit.curveIndex);
    const double t = hit.curveParam;
    switch (m_mode) {
      case IntegratorDesc::Debug::CurveId:
        return idColor(hit.curveIndex);
      case IntegratorDesc::Debug::T: {
        const Interval dom = cd.curve->domain();
        return viridis(static_cast<float>(normalizeInRange(t, dom.lo, dom.hi)));
      }
      case IntegratorDesc::Debug::Speed: {
        const CurveRanges& rg = m_ranges[hit.curveIndex];
        const double speed = glm::length(cd.curve->evaluate(t).d1);
        return viridis(static_cast<float>(normalizeInRange(speed, rg.speedMin, rg.speedMax)));
      }
      case IntegratorDesc::Debug::Curvature: {
        const CurveRanges& rg = m_ranges[hit.curveIndex];
        return viridis(static_cast<float>(curvatureColorParam(curvature(*cd.curve, t), rg)));
      }
      case IntegratorDesc::Debug::Normal:
        break;
    }
    return glm::vec3(0.5f);
  }

  const IntegratorContext& m_ctx;
  IntegratorDesc::Debug m_mode;
  std::vector<CurveRanges> m_ranges;
};

}  // namespace

std::unique_ptr<Integrator> makeIntegrator(const IntegratorContext& context) {
  switch (context.desc().integrator.type) {
    case IntegratorDesc::Type::Path:
      return makePathIntegrator(context);
    case IntegratorDesc::Type::Ao:
      return std::make_unique<AoIntegrator>(context);
    case IntegratorDesc::Type::Debug:
      return std::make_unique<DebugIntegrator>(context);
  }
  return makePathIntegrator(context);
}

}  // namespace ct
