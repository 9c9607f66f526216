#pragma once
// Cameras: perspective (pinhole or thin lens) and orthographic.
//
// Raster conventions (used by generateRay and project):
// - Raster coordinates (x, y) are continuous, x to the right, y DOWN, with the
//   image's top-left corner at (0, 0) and its bottom-right at (width, height).
// - Pixel (i, j) (column i, row j; row 0 is the top row of the image) covers
//   [i, i+1) x [j, j+1); its centre is (i + 0.5, j + 0.5). The pixel a raster
//   point falls in is (floor(x), floor(y)).
// - The view axis passes through the image centre (width/2, height/2).
// - Perspective: the image spans the vertical field of view `fov` from the top
//   edge (y = 0) to the bottom edge (y = height); horizontally the same scale,
//   so the horizontal extent is fov scaled by width/height in tangent space.
// - Orthographic: the image spans `height` world units vertically and
//   height * width / imageHeight horizontally; pixels are square.
// - Camera frame: forward = normalize(look_at - eye), right = normalize(forward x up),
//   trueUp = right x forward. Raster +x is `right`, raster -y is `trueUp`.
// - Thin lens (perspective with aperture > 0): the lens is a disk of radius
//   `aperture` at the eye, perpendicular to forward; points on the plane at
//   distance focus_distance along forward are in focus (project() maps those,
//   and all points for a pinhole, exactly).

#include "geometry/ray.h"
#include "scene/scene_desc.h"

#include <glm/vec2.hpp>

#include <cstddef>
#include <optional>

namespace ct {

class Camera {
 public:
  /// Camera for an image of width x height pixels. Throws std::invalid_argument for a
  /// degenerate setup (eye == look_at, up parallel to the view direction, fov outside (0, 180)).
  Camera(const CameraDesc& desc, int width, int height);

  /// Primary ray through raster point `raster`; lensSample in [0,1)^2 picks the
  /// point on the lens (ignored for pinhole and orthographic cameras). Direction is unit length.
  Ray generateRay(glm::dvec2 raster, glm::vec2 lensSample = {0.5f, 0.5f}) const;
  /// out[i] = generateRay(raster[i], lensSample[i]) for i < n, bit-identical. One loop over many
  /// rays lets the compiler pair the double divisions and square roots of neighbouring rays.
  void generateRays(const glm::dvec2* raster, const glm::vec2* lensSample, Ray* out, std::size_t n) const;

  /// Raster coordinates of a world point (see conventions above), or nullopt when
  /// the point is not in front of the camera. Not clipped to the image.
  std::optional<glm::dvec2> project(const Vec3& world) const;

  /// Distance of a world point along the view axis (camera-space depth).
  double depth(const Vec3& world) const;

  /// Size of one pixel in world units at the focus plane (orthographic: everywhere).
  double pixelSize() const;

  /// True if generateRay uses its lens sample (perspective with aperture > 0).
  bool usesLens() const { return m_type == CameraDesc::Type::Perspective && m_aperture > 0.0; }

  int width() const { return m_width; }
  int height() const { return m_height; }
  const Vec3& eye() const { return m_eye; }
  const Vec3& forward() const { return m_forward; }

 private:
  CameraDesc::Type m_type;
  int m_width, m_height;
  Vec3 m_eye, m_forward, m_right, m_up;
  double m_tanHalfFov = 0.0;  ///< perspective: tan(fov / 2)
  double m_halfHeight = 0.0;  ///< orthographic: half the view height
  double m_aperture = 0.0;
  double m_focusDistance = 1.0;
};

}  // namespace ct
