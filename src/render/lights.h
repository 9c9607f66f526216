#pragma once
// Lights (LightDesc). Units and meaning of `color` x `intensity` (= C):
// - distant:     irradiance C on a surface facing the light; with angle > 0 the light is
//                a disk of that angular DIAMETER (degrees) of uniform radiance
//                C / solid angle, sampled uniformly in its cone; angle = 0 is a delta light.
// - point:       radiant intensity C (irradiance C / d^2 at distance d), a delta light.
// - sphere:      emitted radiance C from the outside of a sphere (position, radius),
//                sampled uniformly in the cone it subtends.
// - quad:        emitted radiance C from the quad position + s edge1 + u edge2, one-sided:
//                it emits towards edge1 x edge2; sampled uniformly by area.
// - sky:         radiance C * mix(horizonColor, zenithColor, max(0, d.y)) from direction d
//                (+y up; below the horizon the horizon colour); sampled cosine-weighted
//                about the surface normal (no importance sampling of the gradient).
// - environment: radiance C * image(d) from a lat-long map (see environment_light.h),
//                importance-sampled by luminance x sin(theta).
// Area lights are seen by camera and BSDF rays but cast no shadows.

#include "geometry/ray.h"
#include "scene/scene_desc.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <limits>
#include <memory>
#include <vector>

namespace ct {

/// A direction towards a light sampled from a shading point.
struct LightSample {
  glm::vec3 wi{0.0f};        ///< unit direction towards the light
  glm::vec3 radiance{0.0f};  ///< radiance arriving along wi (delta lights: irradiance-like weight)
  float pdf = 0.0f;          ///< solid-angle density (1 for delta lights)
  float distance = std::numeric_limits<float>::infinity();  ///< to the sampled point; inf = infinitely far
  glm::vec3 point{0.0f};     ///< the sampled point (finite lights)
};

class Light {
 public:
  virtual ~Light() = default;
  /// Samples a direction towards the light from point p with unit shading normal n
  /// (n may be 0 when there is no surface). False when nothing can arrive.
  virtual bool sample(const glm::vec3& p, const glm::vec3& n, glm::vec2 u, LightSample& out) const = 0;
  /// Density with which sample() from (p, n) picks direction wi; 0 for delta lights.
  virtual float pdf(const glm::vec3& p, const glm::vec3& n, const glm::vec3& wi) const = 0;
  /// True for point and zero-angle distant lights (never hit by rays, no MIS).
  virtual bool isDelta() const { return false; }
  /// True for lights at infinity that escaping rays see (sky, environment, distant with angle).
  virtual bool isInfinite() const { return false; }
  /// Radiance arriving from direction dir at infinity (infinite lights only).
  virtual glm::vec3 radianceFrom(const glm::vec3& /*dir*/) const { return glm::vec3(0.0f); }
  /// Area lights: the nearest hit of ray in (ray.tnear, tmax), its distance and the radiance sent back.
  virtual bool intersect(const Ray& /*ray*/, float /*tmax*/, float& /*t*/, glm::vec3& /*radiance*/) const {
    return false;
  }
};

/// The lights of a scene. Throws std::runtime_error naming the light for invalid parameters
/// (e.g. a non-positive sphere radius or an unreadable environment map).
std::vector<std::unique_ptr<Light>> makeLights(const std::vector<LightDesc>& descs);

/// One light.
std::unique_ptr<Light> makeLight(const LightDesc& desc);

}  // namespace ct
