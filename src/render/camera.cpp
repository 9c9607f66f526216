#include "render/camera.h"

#include "render/sampling.h"

#include <glm/geometric.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace ct {

Camera::Camera(const CameraDesc& desc, int width, int height)
    : m_type(desc.type), m_width(width), m_height(height), m_eye(desc.eye) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("camera: image size must be positive, got " + std::to_string(width) + "x" +
                                std::to_string(height));
  }
  const Vec3 view = desc.lookAt - desc.eye;
  const double viewLength = glm::length(view);
  if (!(viewLength > 0.0)) throw std::invalid_argument("camera: eye and look_at coincide");
  m_forward = view / viewLength;
  const Vec3 side = glm::cross(m_forward, desc.up);
  if (glm::length(side) < 1e-9 * glm::length(desc.up) || glm::length(desc.up) == 0.0) {
    throw std::invalid_argument("camera: up is zero or parallel to the view direction");
  }
  m_right = glm::normalize(side);
  m_up = glm::cross(m_right, m_forward);
  if (m_type == CameraDesc::Type::Perspective) {
    if (!(desc.fov > 0.0 && desc.fov < 180.0)) {
      throw std::invalid_argument("camera: fov must be in (0, 180) degrees, got " + std::to_string(desc.fov));
    }
    m_tanHalfFov = std::tan(desc.fov * 0.5 * 3.14159265358979323846 / 180.0);
    m_aperture = std::max(0.0, desc.aperture);
    m_focusDistance = desc.focusDistance > 0.0 ? desc.focusDistance : viewLength;
  } else {
    if (!(desc.height > 0.0)) {
      throw std::invalid_argument("camera: orthographic height must be positive, got " +
                                  std::to_string(desc.height));
    }
    m_halfHeight = 0.5 * desc.height;
  }
}

Ray Camera::generateRay(glm::dvec2 raster, glm::vec2 lensSample) const {
  // Screen coordinates: (sx, sy) in [-aspect, aspect] x [-1, 1], +sy up.
  const double sx = (2.0 * raster.x - m_width) / m_height;
  const double sy = (m_height - 2.0 * raster.y) / m_height;
  Ray ray;
  if (m_type == CameraDesc::Type::Orthographic) {
    const Vec3 origin = m_eye + m_right * (sx * m_halfHeight) + m_up * (sy * m_halfHeight);
    ray.origin = Vec3f(origin);
    ray.direction = Vec3f(m_forward);
    return ray;
  }
  const Vec3 dir = m_forward + m_right * (sx * m_tanHalfFov) + m_up * (sy * m_tanHalfFov);
  if (m_aperture <= 0.0) {
    ray.origin = Vec3f(m_eye);
    ray.direction = Vec3f(glm::normalize(dir));
    return ray;
  }
  // Thin lens: all rays through a lens point meet the pinhole ray at the focus plane.
  const Vec3 focusPoint = m_eye + dir * m_focusDistance;  // dir has unit forward component
  const glm::vec2 disk = sampleConcentricDisk(lensSample);
  const Vec3 lensPoint = m_eye + m_right * (m_aperture * disk.x) + m_up * (m_aperture * disk.y);
  ray.origin = Vec3f(lensPoint);
  ray.direction = Vec3f(glm::normalize(focusPoint - lensPoint));
  return ray;
}

void Camera::generateRays(const glm::dvec2* raster, const glm::vec2* lensSample, Ray* out, std::size_t n) const {
  for (std::size_t i = 0; i < n; ++i) out[i] = generateRay(raster[i], lensSample[i]);
}

std::optional<glm::dvec2> Camera::project(const Vec3& world) const {
  const Vec3 d = world - m_eye;
  const double z = glm::dot(d, m_forward);
  double sx, sy;
  if (m_type == CameraDesc::Type::Orthographic) {
    sx = glm::dot(d, m_right) / m_halfHeight;
    sy = glm::dot(d, m_up) / m_halfHeight;
  } else {
    if (!(z > 0.0)) return std::nullopt;
    sx = glm::dot(d, m_right) / (z * m_tanHalfFov);
    sy = glm::dot(d, m_up) / (z * m_tanHalfFov);
  }
  // Inverse of the screen mapping in generateRay.
  return glm::dvec2((sx * m_height + m_width) * 0.5, (m_height - sy * m_height) * 0.5);
}

double Camera::depth(const Vec3& world) const { return glm::dot(world - m_eye, m_forward); }

double Camera::pixelSize() const {
  if (m_type == CameraDesc::Type::Orthographic) return 2.0 * m_halfHeight / m_height;
  return 2.0 * m_tanHalfFov * m_focusDistance / m_height;
}

}  // namespace ct
