#include "render/lights.h"

#include "render/environment_light.h"
#include "render/sampling.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ct {

namespace {

glm::vec3 power(const LightDesc& d) { return glm::vec3(d.color) * static_cast<float>(d.intensity); }

[[noreturn]] void badLight(const LightDesc& d, const std::string& message) {
  std::string where = d.loc.file.empty() ? std::string("light") : d.loc.file.str() + ": " + d.loc.path;
  throw std::runtime_error(where + ": " + message);
}

class DistantLight final : public Light {
 public:
  DistantLight(const LightDesc& d) : m_dir(glm::normalize(glm::vec3(d.direction))) {
    const double halfAngle = 0.5 * d.angle * 3.14159265358979323846 / 180.0;
    m_cosMax = static_cast<float>(std::cos(halfAngle));
    m_delta = !(halfAngle > 1e-6);
    // Irradiance at normal incidence is C, so the disk's radiance is C / solid angle.
    m_radiance = m_delta ? power(d) : power(d) / coneSolidAngle(m_cosMax);
  }
  bool sample(const glm::vec3&, const glm::vec3&, glm::vec2 u, LightSample& out) const override {
    if (m_delta) {
      out.wi = m_dir;
      out.pdf = 1.0f;
    } else {
      out.wi = glm::normalize(Frame(m_dir).toWorld(sampleUniformCone(u, m_cosMax)));
      out.pdf = 1.0f / coneSolidAngle(m_cosMax);
    }
    out.radiance = m_radiance;
    out.distance = std::numeric_limits<float>::infinity();
    return true;
  }
  float pdf(const glm::vec3&, const glm::vec3&, const glm::vec3& wi) const override {
    if (m_delta || glm::dot(wi, m_dir) < m_cosMax) return 0.0f;
    return 1.0f / coneSolidAngle(m_cosMax);
  }
  bool isDelta() const override { return m_delta; }
  bool isInfinite() const override { return !m_delta; }
  glm::vec3 radianceFrom(const glm::vec3& dir) const override {
    return !m_delta && glm::dot(dir, m_dir) >= m_cosMax ? m_radiance : glm::vec3(0.0f);
  }

 private:
  glm::vec3 m_dir;
  float m_cosMax = 1.0f;
  bool m_delta = true;
  glm::vec3 m_radiance{0.0f};
};

class PointLight final : public Light {
 public:
  explicit PointLight(const LightDesc& d) : m_pos(d.position), m_intensity(power(d)) {}
  bool sample(const glm::vec3& p, const glm::vec3&, glm::vec2, LightSample& out) const override {
    const glm::vec3 d = m_pos - p;
    const float d2 = glm::dot(d, d);
    if (!(d2 > 0.0f)) return false;
    out.distance = std::sqrt(d2);
    out.wi = d / out.distance;
    out.radiance = m_intensity / d2;
    out.pdf = 1.0f;
    out.point = m_pos;
    return true;
  }
  float pdf(const glm::vec3&, const glm::vec3&, const glm::vec3&) const override { return 0.0f; }
  bool isDelta() const override { return true; }

 private:
  glm::vec3 m_pos;
  glm::vec3 m_intensity;
};

class SphereLight final : public Light {
 public:
  explicit SphereLight(const LightDesc& d)
      : m_center(d.position), m_radius(static_cast<float>(d.radius)), m_radiance(power(d)) {
    if (!(d.radius > 0.0)) badLight(d, "sphere light radius must be positive, got " + std::to_string(d.radius));
  }
  bool sample(const glm::vec3& p, const glm::vec3&, glm::vec2 u, LightSample& out) const override {
    const glm::vec3 toC = m_center - p;
    const float dist2 = glm::dot(toC, toC);
    const float r2 = m_radius * m_radius;
    if (dist2 <= r2 * 1.0001f) return false;  // inside or on the sphere: it emits outwards only
    const float dist = std::sqrt(dist2);
    const float sin2Max = r2 / dist2;
    const float cosMax = std::sqrt(std::max(0.0f, 1.0f - sin2Max));
    const glm::vec3 axis = toC / dist;
    out.wi = glm::normalize(Frame(axis).toWorld(sampleUniformCone(u, cosMax)));
    // Nearest intersection of p + t wi with the sphere (the tangent distance if rounding misses it).
    const float b = glm::dot(out.wi, toC);
    const float disc = b * b - (dist2 - r2);
    out.distance = disc > 0.0f ? b - std::sqrt(disc) : std::sqrt(std::max(0.0f, dist2 - r2));
    out.point = p + out.wi * out.distance;
    out.radiance = m_radiance;
    out.pdf = 1.0f / coneSolidAngle(cosMax);
    return true;
  }
  float pdf(const glm::vec3& p, const glm::vec3&, const glm::vec3& wi) const override {
    const glm::vec3 toC = m_center - p;
    const float dist2 = glm::dot(toC, toC);
    const float r2 = m_radius * m_radius;
    if (dist2 <= r2 * 1.0001f) return 0.0f;
    const float cosMax = std::sqrt(std::max(0.0f, 1.0f - r2 / dist2));
    if (glm::dot(wi, toC) < cosMax * std::sqrt(dist2)) return 0.0f;
    return 1.0f / coneSolidAngle(cosMax);
  }
  bool intersect(const Ray& ray, float tmax, float& t, glm::vec3& radiance) const override {
    const glm::vec3 dir = glm::normalize(ray.direction);
    const float scale = glm::length(ray.direction);
    const glm::vec3 oc = ray.origin - m_center;
    const float b = glm::dot(oc, dir);
    const float c = glm::dot(oc, oc) - m_radius * m_radius;
    if (c <= 0.0f) return false;  // origin inside: the inside does not emit
    const float disc = b * b - c;
    if (disc < 0.0f) return false;
    const float tHit = (-b - std::sqrt(disc)) / scale;
    if (!(tHit > ray.tnear && tHit < tmax)) return false;
    t = tHit;
    radiance = m_radiance;
    return true;
  }

 private:
  glm::vec3 m_center;
  float m_radius;
  glm::vec3 m_radiance;
};

class QuadLight final : public Light {
 public:
  explicit QuadLight(const LightDesc& d)
      : m_corner(d.position), m_e1(d.edge1), m_e2(d.edge2), m_radiance(power(d)) {
    const glm::vec3 c = glm::cross(m_e1, m_e2);
    m_area = glm::length(c);
    if (!(m_area > 0.0f)) badLight(d, "quad light edges are parallel or zero");
    m_normal = c / m_area;
  }
  bool sample(const glm::vec3& p, const glm::vec3&, glm::vec2 u, LightSample& out) const override {
    const glm::vec3 q = m_corner + u.x * m_e1 + u.y * m_e2;
    const glm::vec3 d = q - p;
    const float d2 = glm::dot(d, d);
    if (!(d2 > 0.0f)) return false;
    const float dist = std::sqrt(d2);
    out.wi = d / dist;
    const float cosL = -glm::dot(out.wi, m_normal);
    if (cosL <= 0.0f) return false;  // behind the emitting side
    out.distance = dist;
    out.point = q;
    out.radiance = m_radiance;
    out.pdf = d2 / (cosL * m_area);  // area density 1/A to solid angle
    return true;
  }
  float pdf(const glm::vec3& p, const glm::vec3&, const glm::vec3& wi) const override {
    float t = 0.0f;
    if (!hit(p, wi, std::numeric_limits<float>::infinity(), t)) return 0.0f;
    const float cosL = -glm::dot(wi, m_normal);
    return t * t / (cosL * m_area);
  }
  bool intersect(const Ray& ray, float tmax, float& t, glm::vec3& radiance) const override {
    const float scale = glm::length(ray.direction);
    float tUnit = 0.0f;
    if (!hit(ray.origin, ray.direction / scale, tmax * scale, tUnit)) return false;
    t = tUnit / scale;
    if (!(t > ray.tnear)) return false;
    radiance = m_radiance;
    return true;
  }

 private:
  /// Front-side hit of the unit-direction ray o + t d, t in (0, tmax).
  bool hit(const glm::vec3& o, const glm::vec3& d, float tmax, float& t) const {
    const float denom = glm::dot(d, m_normal);
    if (denom >= 0.0f) return false;
    t = glm::dot(m_corner - o, m_normal) / denom;
    if (!(t > 0.0f && t < tmax)) return false;
    // Coordinates in the (possibly non-orthogonal) edge basis via the dual vectors.
    const glm::vec3 rel = o + t * d - m_corner;
    const float e11 = glm::dot(m_e1, m_e1), e12 = glm::dot(m_e1, m_e2), e22 = glm::dot(m_e2, m_e2);
    const float r1 = glm::dot(rel, m_e1), r2 = glm::dot(rel, m_e2);
    const float det = e11 * e22 - e12 * e12;
    const float s = (r1 * e22 - r2 * e12) / det;
    const float v = (r2 * e11 - r1 * e12) / det;
    return s >= 0.0f && s <= 1.0f && v >= 0.0f && v <= 1.0f;
  }

  glm::vec3 m_corner, m_e1, m_e2;
  glm::vec3 m_radiance;
  glm::vec3 m_normal{0.0f};
  float m_area = 0.0f;
};

class SkyLight final : public Light {
 public:
  explicit SkyLight(const LightDesc& d)
      : m_horizon(glm::vec3(d.horizonColor) * power(d)), m_zenith(glm::vec3(d.zenithColor) * power(d)) {}
  bool sample(const glm::vec3&, const glm::vec3& n, glm::vec2 u, LightSample& out) const override {
    if (glm::dot(n, n) > 0.0f) {
      out.wi = glm::normalize(Frame(n).toWorld(sampleCosineHemisphere(u)));
    } else {
      out.wi = sampleUniformSphere(u);
    }
    out.pdf = pdf(glm::vec3(0.0f), n, out.wi);
    if (!(out.pdf > 0.0f)) return false;
    out.radiance = radianceFrom(out.wi);
    out.distance = std::numeric_limits<float>::infinity();
    return true;
  }
  float pdf(const glm::vec3&, const glm::vec3& n, const glm::vec3& wi) const override {
    if (!(glm::dot(n, n) > 0.0f)) return 1.0f / (4.0f * kPi);
    return std::max(0.0f, glm::dot(n, wi)) * kInvPi;
  }
  bool isInfinite() const override { return true; }
  glm::vec3 radianceFrom(const glm::vec3& dir) const override {
    const float s = std::clamp(dir.y, 0.0f, 1.0f);
    return m_horizon + (m_zenith - m_horizon) * s;
  }

 private:
  glm::vec3 m_horizon, m_zenith;
};

}  // namespace

std::unique_ptr<Light> makeLight(const LightDesc& d) {
  switch (d.type) {
    case LightDesc::Type::Distant:
      if (!(glm::length(d.direction) > 0.0)) badLight(d, "distant light direction is zero");
      return std::make_unique<DistantLight>(d);
    case LightDesc::Type::Point:
      return std::make_unique<PointLight>(d);
    case LightDesc::Type::Sphere:
      return std::make_unique<SphereLight>(d);
    case LightDesc::Type::Quad:
      return std::make_unique<QuadLight>(d);
    case LightDesc::Type::Sky:
      return std::make_unique<SkyLight>(d);
    case LightDesc::Type::Environment:
      return EnvironmentLight::fromDesc(d);
  }
  badLight(d, "unknown light type");
}

std::vector<std::unique_ptr<Light>> makeLights(const std::vector<LightDesc>& descs) {
  std::vector<std::unique_ptr<Light>> lights;
  lights.reserve(descs.size());
  for (const LightDesc& d : descs) lights.push_back(makeLight(d));
  return lights;
}

}  // namespace ct
