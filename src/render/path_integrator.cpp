#include "render/path_integrator.h"

#include "render/hair_vertex.h"
#include "render/sampling.h"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace ct {

namespace {

float maxComponent(const glm::vec3& v) { return std::max(v.x, std::max(v.y, v.z)); }

/// Largest colour component a single contribution may have once the path has
/// scattered off a diffuse or plastic surface (see integrator.h).
constexpr float kCausticClamp = 3.0f;

glm::vec3 clampContribution(const glm::vec3& c, bool clamp) {
  if (!clamp) return c;
  const float m = maxComponent(c);
  return m > kCausticClamp ? c * (kCausticClamp / m) : c;
}

class PathIntegrator final : public Integrator {
 public:
  explicit PathIntegrator(const IntegratorContext& ctx) : m_ctx(ctx), m_maxDepth(ctx.desc().integrator.maxDepth) {}

  SampleResult trace(const Ray& cameraRay, const SurfaceHit* first, PixelSampler& sampler,
                     std::uint64_t& rays) const override {
    const TraceableScene& scene = m_ctx.scene();
    const auto& lights = m_ctx.lights();
    SampleResult result;
    glm::vec3 radiance(0.0f);
    glm::vec3 beta(1.0f);
    // The previous vertex, for MIS weights of BSDF-sampled rays that reach a light.
    float prevPdf = 0.0f;
    glm::vec3 prevP(0.0f), prevN(0.0f);
    bool afterDiffuse = false;  // the path has scattered off a diffuse or plastic surface
    Ray ray = cameraRay;

    for (int depth = 0;; ++depth) {
      SurfaceHit hit;
      ++rays;
      bool found;
      if (depth == 0) {
        found = first != nullptr;
        if (found) hit = *first;
      } else {
        found = scene.intersect(ray, hit);
      }
      const glm::vec3 dir = glm::normalize(ray.direction);
      const float tmax = found ? hit.distance : std::numeric_limits<float>::infinity();

      float tLight = 0.0f;
      glm::vec3 le(0.0f);
      int lightIndex = -1;
      if (m_ctx.intersectAreaLights(ray, tmax, tLight, le, lightIndex)) {
        if (depth == 0) {
          radiance += le;
          result.alpha = 1.0f;
        } else {
          radiance += clampContribution(
              beta * le * powerHeuristic(prevPdf, lights[lightIndex]->pdf(prevP, prevN, dir)), afterDiffuse);
        }
        break;
      }
      if (!found) {
        if (depth == 0) {
          radiance += m_ctx.cameraMiss(dir);
        } else {
          for (const auto& l : lights) {
            if (!l->isInfinite()) continue;
            radiance += clampContribution(
                beta * l->radianceFrom(dir) * powerHeuristic(prevPdf, l->pdf(prevP, prevN, dir)), afterDiffuse);
          }
        }
        break;
      }

      const ShadingPoint sp = makeShadingPoint(hit, ray.direction);
      const Bsdf& bsdf = m_ctx.material(hit.material);
      if (depth == 0) {
        result.alpha = 1.0f;
        result.normal = sp.ns;
        result.albedo = bsdf.isEmissive() ? glm::min(bsdf.emission(), glm::vec3(1.0f)) : bsdf.color();
      }
      if (bsdf.isEmissive()) {
        // Emissive surfaces are not light-sampled, so BSDF sampling alone finds them (weight 1).
        radiance += clampContribution(beta * bsdf.emission(), afterDiffuse);
        break;
      }
      if (depth >= m_maxDepth) break;

      const Frame frame(sp.ns);
      const glm::vec3 wo = frame.toLocal(sp.wo);
      // Hair scatters over the whole sphere in its fibre frame, and rays leave the
      // fibre where they exit it (hair_vertex.h); lights then sample the whole sphere (n = 0).
      std::optional<HairVertex> hair;
      if (const HairBsdf* hb = bsdf.hair()) hair.emplace(*hb, hit, sp.wo, m_ctx.desc());
      const glm::vec3 lightNormal = hair ? glm::vec3(0.0f) : sp.ns;

      // Next-event estimation: one sample of every light.
      for (const auto& l : lights) {
        const glm::vec2 u = sampler.next2D();
        LightSample ls;
        if (!l->sample(sp.position, lightNormal, u, ls) || !(ls.pdf > 0.0f) || !(maxComponent(ls.radiance) > 0.0f)) {
          continue;
        }
        glm::vec3 f(0.0f), wiLocal(0.0f);
        if (hair) {
          f = hair->eval(ls.wi);
        } else {
          if (glm::dot(ls.wi, sp.ng) <= 0.0f) continue;  // below the surface
          wiLocal = frame.toLocal(ls.wi);
          f = bsdf.eval(wo, wiLocal) * wiLocal.z;
        }
        if (!(maxComponent(f) > 0.0f)) continue;
        Ray shadow;
        if (!hair) {
          shadow = std::isinf(ls.distance) ? scene.spawnRay(hit, ls.wi) : scene.spawnRayTo(hit, ls.point);
        } else {
          shadow = std::isinf(ls.distance) ? scene.spawnRay(hair->exitPoint(ls.wi), ls.wi)
                                           : scene.spawnRayTo(hair->exitPointTowards(ls.point), ls.point);
        }
        ++rays;
        if (scene.occluded(shadow)) continue;
        const float w =
            l->isDelta() ? 1.0f : powerHeuristic(ls.pdf, hair ? hair->pdf(ls.wi) : bsdf.pdf(wo, wiLocal));
        radiance += clampContribution(beta * f * ls.radiance * (w / ls.pdf), afterDiffuse);
      }

      // Continue the path by sampling the BSDF.
      const float uLobe = sampler.next1D();
      const glm::vec2 u = sampler.next2D();
      glm::vec3 wi(0.0f);
      if (hair) {
        glm::vec3 weight(0.0f);
        if (!hair->sample(uLobe, u, wi, weight, prevPdf)) break;
        beta *= weight;
      } else {
        BsdfSample bs;
        if (!bsdf.sample(wo, uLobe, u, bs)) break;
        wi = glm::normalize(frame.toWorld(bs.wi));
        if (glm::dot(wi, sp.ng) <= 0.0f) break;  // would pass through the geometric surface
        beta *= bs.f * (bs.wi.z / bs.pdf);
        prevPdf = bs.pdf;
      }
      prevP = sp.position;
      prevN = lightNormal;
      // Hair, like metal, does not start the caustic clamp: its glints and
      // multiple scattering are the look.
      afterDiffuse = afterDiffuse || (bsdf.type() != MaterialDesc::Type::Conductor && !hair);

      if (depth >= 3) {
        // Russian roulette: survive with probability ~ throughput, reweight survivors.
        const float q = std::min(0.95f, maxComponent(beta));
        if (!(sampler.next1D() < q)) break;
        beta /= q;
      }
      ray = hair ? scene.spawnRay(hair->exitPoint(wi), wi) : scene.spawnRay(hit, wi);
    }

    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(radiance[k])) radiance[k] = 0.0f;  // never let one bad sample poison a pixel
    }
    result.radiance = radiance;
    return result;
  }

 private:
  const IntegratorContext& m_ctx;
  int m_maxDepth;
};

}  // namespace

std::unique_ptr<Integrator> makePathIntegrator(const IntegratorContext& context) {
  return std::make_unique<PathIntegrator>(context);
}

}  // namespace ct
