#pragma once
// A lat-long (equirectangular) environment map light.
//
// Mapping of a unit direction d (+y up) to image coordinates (u, v) in [0,1)^2,
// u to the right, v down (row 0 at the top):
//   theta = acos(d.y)            v = theta / pi        (top row = straight up)
//   phi   = atan2(d.x, -d.z)     u = 0.5 + phi / (2 pi) (image centre = the -z direction)
// `rotation` (degrees) turns the map about +y: a positive angle moves the image
// centre from -z towards -x (the map turns counter-clockwise seen from above).
// Texels are looked up without interpolation, so sampling and evaluation agree.

#include "render/lights.h"
#include "render/sampling.h"

#include <string>
#include <vector>

namespace ct {

class EnvironmentLight final : public Light {
 public:
  /// pixels: width * height RGB triples, rows top to bottom, already scaled by color x intensity.
  EnvironmentLight(std::vector<glm::vec3> pixels, int width, int height, float rotationDegrees);
  /// Reads the map with ct::readImage (1, 3 or more channels; the first three are RGB).
  static std::unique_ptr<EnvironmentLight> fromDesc(const LightDesc& desc);

  bool sample(const glm::vec3& p, const glm::vec3& n, glm::vec2 u, LightSample& out) const override;
  float pdf(const glm::vec3& p, const glm::vec3& n, const glm::vec3& wi) const override;
  bool isInfinite() const override { return true; }
  glm::vec3 radianceFrom(const glm::vec3& dir) const override;

  /// Image coordinates of a world direction (including the rotation).
  glm::vec2 directionToUv(const glm::vec3& dir) const;
  /// World direction of image coordinates (including the rotation).
  glm::vec3 uvToDirection(glm::vec2 uv) const;

 private:
  std::vector<glm::vec3> m_pixels;
  int m_width, m_height;
  float m_cosRot, m_sinRot;
  Distribution2D m_distribution;
};

}  // namespace ct
