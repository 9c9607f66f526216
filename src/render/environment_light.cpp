#include "render/environment_light.h"

#include "image/image_io.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ct {

EnvironmentLight::EnvironmentLight(std::vector<glm::vec3> pixels, int width, int height, float rotationDegrees)
    : m_pixels(std::move(pixels)), m_width(width), m_height(height) {
  const float a = rotationDegrees * kPi / 180.0f;
  m_cosRot = std::cos(a);
  m_sinRot = std::sin(a);
  // Importance ~ luminance x sin(theta): the solid angle of a row shrinks towards the poles.
  std::vector<float> weights(static_cast<std::size_t>(width) * height);
  for (int y = 0; y < height; ++y) {
    const float sinTheta = std::sin(kPi * (static_cast<float>(y) + 0.5f) / static_cast<float>(height));
    for (int x = 0; x < width; ++x) {
      const glm::vec3& c = m_pixels[static_cast<std::size_t>(y) * width + x];
      weights[static_cast<std::size_t>(y) * width + x] =
          std::max(0.0f, 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z) * sinTheta;
    }
  }
  m_distribution = Distribution2D(weights, width, height);
}

std::unique_ptr<EnvironmentLight> EnvironmentLight::fromDesc(const LightDesc& desc) {
  if (desc.file.empty()) {
    throw std::runtime_error(desc.loc.file.str() + ": " + desc.loc.path + ": environment light needs a `file`");
  }
  Image image;
  try {
    image = readImage(desc.file);
  } catch (const ImageError& e) {
    // Say which light of which scene wants the file, like the scene parser's errors.
    std::string where = desc.loc.file;
    if (desc.loc.line > 0) where += ":" + std::to_string(desc.loc.line) + ":" + std::to_string(desc.loc.column);
    throw ImageError(where + ": " + desc.loc.path + "/file: environment map: " + e.what());
  }
  if (image.width <= 0 || image.height <= 0 || image.channelCount() <= 0) {
    throw std::runtime_error("environment map " + desc.file + " is empty");
  }
  const glm::vec3 scale = glm::vec3(desc.color) * static_cast<float>(desc.intensity);
  std::vector<glm::vec3> pixels(static_cast<std::size_t>(image.width) * image.height);
  const int nc = image.channelCount();
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      glm::vec3 c(image.at(x, y, 0));
      if (nc >= 3) c = glm::vec3(image.at(x, y, 0), image.at(x, y, 1), image.at(x, y, 2));
      for (int k = 0; k < 3; ++k) {
        if (!std::isfinite(c[k]) || c[k] < 0.0f) c[k] = 0.0f;
      }
      pixels[static_cast<std::size_t>(y) * image.width + x] = c * scale;
    }
  }
  return std::make_unique<EnvironmentLight>(std::move(pixels), image.width, image.height,
                                            static_cast<float>(desc.rotation));
}

glm::vec2 EnvironmentLight::directionToUv(const glm::vec3& dir) const {
  // Undo the rotation R_y(angle): map direction = R_y(-angle) dir.
  const glm::vec3 d(m_cosRot * dir.x - m_sinRot * dir.z, dir.y, m_sinRot * dir.x + m_cosRot * dir.z);
  const float theta = std::acos(std::clamp(d.y, -1.0f, 1.0f));
  const float phi = std::atan2(d.x, -d.z);
  float u = 0.5f + phi / (2.0f * kPi);
  u -= std::floor(u);
  return {std::min(u, 0x1.fffffep-1f), std::min(theta / kPi, 0x1.fffffep-1f)};
}

glm::vec3 EnvironmentLight::uvToDirection(glm::vec2 uv) const {
  const float theta = uv.y * kPi;
  const float phi = (uv.x - 0.5f) * 2.0f * kPi;
  const glm::vec3 d(std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi));
  // R_y(angle): x' = x cos + z sin, z' = -x sin + z cos.
  return {m_cosRot * d.x + m_sinRot * d.z, d.y, -m_sinRot * d.x + m_cosRot * d.z};
}

glm::vec3 EnvironmentLight::radianceFrom(const glm::vec3& dir) const {
  const glm::vec2 uv = directionToUv(dir);
  const int x = std::clamp(static_cast<int>(uv.x * static_cast<float>(m_width)), 0, m_width - 1);
  const int y = std::clamp(static_cast<int>(uv.y * static_cast<float>(m_height)), 0, m_height - 1);
  return m_pixels[static_cast<std::size_t>(y) * m_width + x];
}

bool EnvironmentLight::sample(const glm::vec3&, const glm::vec3&, glm::vec2 u, LightSample& out) const {
  float pdfUv = 0.0f;
  const glm::vec2 uv = m_distribution.sample(u, pdfUv);
  const float sinTheta = std::sin(uv.y * kPi);
  if (!(pdfUv > 0.0f) || !(sinTheta > 0.0f)) return false;
  out.wi = uvToDirection(uv);
  // d(omega) = sin(theta) d(theta) d(phi) = 2 pi^2 sin(theta) du dv.
  out.pdf = pdfUv / (2.0f * kPi * kPi * sinTheta);
  out.radiance = radianceFrom(out.wi);
  out.distance = std::numeric_limits<float>::infinity();
  return true;
}

float EnvironmentLight::pdf(const glm::vec3&, const glm::vec3&, const glm::vec3& wi) const {
  const glm::vec2 uv = directionToUv(wi);
  const float sinTheta = std::sin(uv.y * kPi);
  if (!(sinTheta > 0.0f)) return 0.0f;
  return m_distribution.pdf(uv) / (2.0f * kPi * kPi * sinTheta);
}

}  // namespace ct
