#pragma once
// Integrators: estimate the radiance arriving along a camera ray.
// - path:  unidirectional path tracing with next-event estimation at every
//          vertex (one sample per light), BSDF sampling, and multiple importance
//          sampling of the two with the power heuristic; at most max_depth
//          scattering events; Russian roulette from the fourth vertex on.
//          Caustic clamp: once a path has scattered off a diffuse or plastic
//          surface, each later contribution is scaled down to a largest colour
//          component of at most 3. This removes the fireflies of caustic paths
//          (diffuse -> glossy metal -> small bright light) at the cost of a little
//          missing energy in caustics; direct light and reflections seen
//          directly in metals are never clamped.
// - ao:    ambient occlusion: one cosine-distributed ray of length ao_distance
//          per sample from the first hit; 1 if it escapes, 0 if it is blocked.
// - debug: flat colours from the first hit: normal (n/2 + 1/2), curve_id
//          (hash colours), t, speed |s(t)| and curvature (viridis-like map,
//          normalised per curve over its own range, t over its domain,
//          curvature on a logarithmic scale: curvatureColorParam).
// Rays that leave the scene see the sky/environment/sun-disk lights, or for
// camera rays when there is no such light the background colour. The
// background colour does not light the scene. With a transparent film,
// camera rays that miss return radiance 0 and alpha 0.

#include "geometry/traceable_scene.h"
#include "render/bsdf.h"
#include "render/curve_ranges.h"
#include "render/film.h"
#include "render/lights.h"
#include "render/sampler.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace ct {

/// Scene data shared, read-only, by every integrator and thread.
class IntegratorContext {
 public:
  IntegratorContext(const SceneDesc& desc, const TraceableScene& scene);

  const SceneDesc& desc() const { return *m_desc; }
  const TraceableScene& scene() const { return *m_scene; }
  const std::vector<std::unique_ptr<Light>>& lights() const { return m_lights; }
  /// Material of a hit (index -1 is the built-in overlay material).
  const Bsdf& material(int index) const;
  /// True if some light is at infinity (sky, environment, sun disk).
  bool hasInfiniteLights() const { return m_hasInfinite; }
  /// Radiance seen by a camera ray that hits nothing (0 for a transparent film).
  glm::vec3 cameraMiss(const glm::vec3& dir) const;
  /// Nearest area light along the ray before tmax: its distance, radiance and index.
  bool intersectAreaLights(const Ray& ray, float tmax, float& t, glm::vec3& radiance, int& light) const;

 private:
  const SceneDesc* m_desc;
  const TraceableScene* m_scene;
  std::vector<std::unique_ptr<Light>> m_lights;
  std::vector<Bsdf> m_materials;
  Bsdf m_overlay;
  bool m_hasInfinite = false;
};

/// The local shading geometry of a hit, with the normals turned towards the viewer.
struct ShadingPoint {
  glm::vec3 position{0.0f};
  glm::vec3 ng{0.0f};  ///< geometric normal, dot(ng, wo) >= 0
  glm::vec3 ns{0.0f};  ///< shading normal on the same side as ng and wo
  glm::vec3 wo{0.0f};  ///< unit direction towards the viewer
};
/// Builds the shading point of hit seen along direction rayDir.
ShadingPoint makeShadingPoint(const SurfaceHit& hit, const glm::vec3& rayDir);

class Integrator {
 public:
  virtual ~Integrator() = default;
  /// Radiance and first-hit data along a camera ray whose first intersection is `first`
  /// (nullptr: it misses). The renderer finds those for a batch of camera rays at once
  /// (TraceableScene::intersectCoherent). `rays` is increased by the rays traced, the
  /// camera ray included.
  virtual SampleResult trace(const Ray& ray, const SurfaceHit* first, PixelSampler& sampler,
                             std::uint64_t& rays) const = 0;
};

/// The integrator the scene asks for (desc.integrator).
std::unique_ptr<Integrator> makeIntegrator(const IntegratorContext& context);

}  // namespace ct
